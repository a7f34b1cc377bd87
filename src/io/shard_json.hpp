// The JSON of a shard.json's common part (io/shard.hpp; shard_json.cpp also defines its read_shard_command) and the
// number encoding of its results, for the writers and readers of the bench and reliability shard files. Private
// (nlohmann-json): src/io and src/bench include it; no public header does.
//
// Numbers: a finite double is written so that it reads back bit for bit (nlohmann's shortest round-trip
// form); +inf, which a JSON number cannot hold, is written as null and read back as +inf.
#pragma once

#include <gearopt/io/shard.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>

namespace gearopt::io {

/// The common part of a shard.json: format, command, shard, fingerprint, version, inputs.
nlohmann::json shard_header_json(const ShardHeader& h);

/// A finite value as a number, +inf (or NaN) as null.
nlohmann::json finite_or_null(double v);
/// A number, or +inf for null.
double number_or_inf(const nlohmann::json& j);

/// Reads the shard file of `dir` (io::shard_file) written for `command`, and calls `read` with its JSON
/// and its header (the file recorded in it). Any missing or mistyped key, inside `read` too, is an
/// InputError naming the file: "FILE: KEY = VALUE violates the rule: a shard.json of gearopt COMMAND --shard".
void read_shard_json(const std::filesystem::path& dir, const std::string& command,
                     const std::function<void(const nlohmann::json&, const ShardHeader&)>& read);

}  // namespace gearopt::io

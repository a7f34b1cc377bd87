// Best-known objective values of named gear pairs (a panel's best_known.toml): the reference of the relative
// errors of gearopt bench, one table per pair (the config's file name without .toml), one key per objective
// ("peak_to_peak_um", "harmonics_um", "robust_mean_plus_k_std_um", "load_range_max_um", ...) and a `how`
// saying how the value was found (methods, seeds, budget). configs/panel/best_known.toml is the panel's.
#pragma once

#include <map>
#include <optional>
#include <string>

namespace gearopt::io {

struct BestKnownEntry {
    std::map<std::string, double> values;  ///< objective name + "_um" -> value [um]
    std::string how;
};
using BestKnownTable = std::map<std::string, BestKnownEntry>;  ///< pair name -> entry

/// Reads a best-known file; every problem of it in one InputError ("FILE: KEY = VALUE violates RULE").
[[nodiscard]] BestKnownTable read_best_known(const std::string& path);

/// The value for `pair` (a config's file name, with or without folder and .toml) and objective `objective`
/// (e.g. "peak_to_peak"), if the table has one.
[[nodiscard]] std::optional<double> best_known_value(const BestKnownTable& table, const std::string& pair,
                                                     const std::string& objective);

/// The name of a pair in such tables: the config's file name without folder and extension.
[[nodiscard]] std::string pair_name(const std::string& config_path);

}  // namespace gearopt::io

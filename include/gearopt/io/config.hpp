// Case configuration (TOML). One file describes a gear pair ([pair], [pinion], [gear]), an optional
// relief design ([relief]) and the settings of the stages that read it. Every key carries its unit in its
// name; unknown keys and missing required keys are errors naming the file, the key, the value and the
// rule (InputError → exit code 2).
#pragma once

#include <gearopt/common/error.hpp>  // load_case throws InputError
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gearopt::io {

/// The parsed TOML file (src/io/toml_reader.hpp): kept opaque so that no public header includes toml++.
struct TomlDocument;
/// The problems found in one file, collected so that all are reported at once (src/io/toml_reader.hpp). The
/// readers below take one optionally: without it the first problem throws InputError.
class Problems;

/// One flank's relief as written in a file: each start in the form it was given (roll angle, length on the
/// line of action or diameter), or none (then it follows from the magnitude: resolve_relief). Converted to
/// roll angles once the geometry is known (resolve_relief). An absent magnitude is 0.
struct FlankReliefInput {
    std::optional<ReliefStart> tip, root;
    double tip_mag_um = 0, root_mag_um = 0;
};

/// Relief as written in a file.
struct ReliefInput {
    ReliefShape shape = ReliefShape::linear;
    FlankReliefInput pinion, gear;
    bool given = false;
};

/// Everything a case file holds.
struct CaseConfig {
    std::string path;
    std::string title;
    PairInput pair;
    ReliefInput relief;
    /// The parsed file, for the stage sections read by later stages (read only in src/io/; shared, so a
    /// copied config refers to the same immutable document).
    std::shared_ptr<const TomlDocument> document;
};

/// A loaded case: configuration, derived geometry and the validated relief design.
struct Case {
    CaseConfig config;
    PairGeometry geometry;
    ReliefDesign relief;
};

/// The line under a plot's title that says which case and load it shows: the case's [case] title (else
/// its file name) and the pinion torque, e.g. "Paper case D: ... — T = 470 N·m".
std::string case_context(const CaseConfig& config, double torque_Nmm);

/// Reads and validates a case file, every section of it: the stage sections too, whether or not the
/// command uses them (validate_stage_sections). Throws one InputError listing every problem of the file,
/// one per line (all missing keys, all unknown keys with a hint each, every value that breaks its rule;
/// the pair's geometry is checked once the gears read cleanly); nothing is written.
Case load_case(const std::string& path);

/// Checks the stage sections ([fem], [contact], [optimizer], [surrogate], [polish], [robust], [dynamics])
/// with the readers of the stages that use them.
void validate_stage_sections(const CaseConfig& config, Problems* problems = nullptr);

/// Converts `r` to roll angles on `geometry` and checks every start in the unit it was given (the message
/// names that key and its allowed range in that unit), then the whole design (validate_relief). A start not
/// given (docs/theory.md §3.2): at the operating pitch point for a zero magnitude, else Harris's long relief
/// from the boundary of single tooth contact (single_contact_roll), moved to the pitch point where that
/// boundary lies beyond it; refused for a contact ratio >= 2. Each such start is described in `notes`.
ReliefDesign resolve_relief(const ReliefInput& r, const PairGeometry& geometry, const std::string& where,
                            std::vector<std::string>* notes = nullptr);

/// Reads a relief design from FILE: a TOML file with a [relief] table, or a result.json of
/// `gearopt optimize` (its "relief" object). A result.json must record the geometry of the pair of
/// `config_path` (`geometry`): one of another pair is refused naming the first differing quantity, e.g.
/// "R.json: geometry.pinion.teeth = 29 violates ... but the config has 23". Validated against `geometry`.
ReliefDesign load_relief_file(const std::string& path, const PairGeometry& geometry, const std::string& config_path,
                              std::vector<std::string>* notes = nullptr);

/// Top-level sections a case file may hold (others are errors).
const std::vector<std::string>& known_sections();

/// One key a reader of a case file looked up: the validator's own view of the file format, from which the
/// configuration reference (docs/configuration.md) is checked so that it cannot drift.
struct ConfigKey {
    std::string table;  ///< the dotted table, e.g. "pair", "relief.pinion"; "" for the top level (sections)
    std::string key;
    std::string kind;       ///< "number", "integer", "string", "boolean", "numbers", "table"; "" if only tested
    bool required = false;  ///< read by a required reader (missing is an error where it was read so)
    std::optional<std::string> fallback;  ///< the value used when absent (readers with a default), as text
    std::string rule;                     ///< the rule checked on reading (the choices for a string), or ""
};

/// Runs `read` (e.g. a load_case; an InputError it throws is caught, the keys looked up until then count) and
/// returns every key the case readers looked up meanwhile on this thread, in order of first look-up, each once.
std::vector<ConfigKey> record_config_keys(const std::function<void()>& read);

}  // namespace gearopt::io

#include <gearopt/contact/ltca.hpp>

namespace gearopt::io {

/// Reads the [fem] and [contact] sections of a case (defaults for what is absent).
contact::EvaluatorSettings read_evaluator_settings(const CaseConfig& config, Problems* problems = nullptr);

}  // namespace gearopt::io

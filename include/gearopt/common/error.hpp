// Error types shared by every stage.
//
// InputError: invalid user input (config file, CLI option, result file). The message names the file,
// the key, the value and the rule it breaks; the CLI maps it to exit code 2.
// NumericalError: an unrecoverable numerical failure (singular matrix, no convergence, NaN); exit code 3.
// Expected numerical outcomes (e.g. contact loss) are reported as status inside results instead.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gearopt {

inline constexpr int kExitInputError = 2;
inline constexpr int kExitNumericalError = 3;

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class NumericalError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// "FILE: KEY = VALUE violates RULE" — the one format of every input error.
template <class Value>
[[nodiscard]] InputError input_error(std::string_view where, std::string_view key, const Value& value,
                                     std::string_view rule) {
    std::ostringstream s;
    s.precision(12);
    s << where << ": " << key << " = " << value << " violates " << rule;
    return InputError(s.str());
}

/// Throws InputError unless `ok`. The texts are views, so a check that passes builds no string (it runs on
/// hot paths: every Hertz evaluation, every Kriging prediction).
template <class Value>
void require(bool ok, std::string_view where, std::string_view key, const Value& value, std::string_view rule) {
    if (!ok) throw input_error(where, key, value, rule);
}

}  // namespace gearopt

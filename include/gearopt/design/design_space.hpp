// The design space of the relief optimisation, as an engineer sets it ([design_space]; docs/theory.md §11,
// the design space): which of the four reliefs (pinion tip, pinion root, gear tip, gear root) may vary, the
// range of each one's magnitude and length in drawing units (or a fixed value), and the manufacturing
// limits every design the optimiser reports obeys:
//   - a minimum relief length L_min on the line of action (default 8 % of the path of contact, the tip
//     zone that ISO 1328-1 leaves out of the profile evaluation range: a shorter relief cannot be checked
//     against its drawing by a standard profile inspection);
//   - a maximum slope C / L (default 20 um/mm, a change of the profile direction of 1.15 deg; steeper is an
//     edge break, which the model's small normal deviation does not describe);
//   - a magnitude resolution (default 1 um): a smaller magnitude is no relief (it is reported as 0).
// The default ranges: magnitudes 0 .. max_magnitude_um; a tip relief may start anywhere from the
// boundary point to the tip, a root relief from the start of active profile to it, the boundary point
// being the operating pitch point C moved into the single-contact zone [B, D] (so the classical long
// relief, which starts at B or D, is always inside; for the usual pairs with C in single contact this
// is the paper's Table 1 range).
//
// The optimiser works on the free parameters only, in design-vector order, of each relief that is neither
// forbidden nor fixed: in the paper's space its start roll [deg] and magnitude [um]; in a space with the
// limits its length position u in [0, 1] and magnitude C [um], the magnitude up to what the slope allows at
// the longest length, the length running from the shortest the limits allow for C (max(range, L_min, C /
// slope)) to the longest of its range as u runs from 0 to 1. That maps the box onto the designs the limits
// allow, without flat regions a projection would make. full() turns them into the complete design (start
// roll [deg], magnitude [um] of each relief); reported() applies the resolution to the design reported.
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/optimize/problem.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gearopt::design {

/// One relief's range, in drawing units. Ranges absent: the defaults above.
struct ReliefRangeSettings {
    bool allowed = true;                                ///< false: no relief here (magnitude 0)
    std::optional<std::array<double, 2>> magnitude_um;  ///< [lo, hi]
    std::optional<double> fixed_magnitude_um;           ///< a fixed magnitude (not optimised)
    std::optional<std::array<double, 2>> length_mm;     ///< [lo, hi] of L_Ca or L_Cf on the line of action
    std::optional<double> fixed_length_mm;              ///< a fixed length (not optimised)
};

struct DesignSpaceSettings {
    /// Design-vector order of the reliefs: pinion tip, pinion root, gear tip, gear root.
    std::array<ReliefRangeSettings, 4> reliefs;
    std::optional<double> min_length_mm;   ///< default kMinLengthShare × the path of contact g_α
    double max_slope_um_per_mm = 20.0;     ///< > 0
    double magnitude_resolution_um = 1.0;  ///< >= 0
    bool manufacturing_limits = true;      ///< false: no minimum length, slope or resolution
    static constexpr double kMinLengthShare = 0.08;

    void validate(const std::string& where) const;  ///< InputError naming `where` and the key
};

class DesignSpace {
public:
    /// The paper's space (Table 1): every relief free, magnitudes 0 .. max_magnitude_um, tip starts from the
    /// operating pitch point to the tip, root starts from the start of active profile to it, no limits.
    static DesignSpace table1(const PairGeometry& g, double max_magnitude_um);
    /// `s` resolved on `g` (InputError for a range outside the flank or an empty one).
    static DesignSpace resolve(const PairGeometry& g, const DesignSpaceSettings& s, double max_magnitude_um);

    [[nodiscard]] std::size_t dimension() const { return free_.size(); }
    /// Of the free parameters (problem units: deg, um).
    [[nodiscard]] opt::Bounds bounds() const;
    /// The complete design (8 values, design-vector order: start roll [deg], magnitude [um] of each relief) of
    /// free parameters `x`.
    [[nodiscard]] std::vector<double> full(std::span<const double> x) const;
    /// The free parameters of a complete design (its nearest point of the space).
    [[nodiscard]] std::vector<double> free(std::span<const double> full_design) const;
    /// A complete design as it is reported: every magnitude below the resolution set to 0, its start at its end.
    [[nodiscard]] std::vector<double> reported(std::span<const double> full_design) const;
    /// Indices of the free parameters in the design vector.
    [[nodiscard]] const std::vector<std::size_t>& free_indices() const { return free_; }
    /// The bounds of all 8 parameters (fixed ones: lower == upper).
    [[nodiscard]] const opt::Bounds& full_bounds() const { return full_; }
    [[nodiscard]] double min_length_mm() const { return min_length_; }
    [[nodiscard]] double max_slope_um_per_mm() const { return max_slope_; }
    [[nodiscard]] double resolution_um() const { return resolution_; }
    [[nodiscard]] bool limited() const { return limited_; }
    /// One line per relief: its range in drawing units, and the limits.
    [[nodiscard]] std::string describe() const;

private:
    struct End {                 // one relief: its flank end and base radius
        double rb = 0, end = 0;  ///< end roll (tip for a tip relief, SAP for a root relief) [rad]
        bool tip = true;
        const char* name = "";
    };
    DesignSpace() = default;
    double length_of(std::size_t relief, double start_deg) const;
    double start_of(std::size_t relief, double length_mm) const;
    void length_range(std::size_t relief, double& lo, double& hi) const;  ///< of the bounds [mm]
    double magnitude_max(std::size_t relief) const;                  ///< the largest magnitude the slope allows [um]
    double shortest(std::size_t relief, double magnitude_um) const;  ///< the shortest length allowed [mm]

    std::array<End, 4> ends_;
    opt::Bounds full_;
    std::vector<std::size_t> free_;
    std::vector<double> fixed_;  ///< the 8 values of the fixed parameters (others unused)
    double min_length_ = 0, max_slope_ = 0, resolution_ = 0;
    bool limited_ = false;
};

}  // namespace gearopt::design

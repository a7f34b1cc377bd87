// Relief designs shared by the tests and the benchmarks (no build-tree macros, so benchmarks can include it).
#pragma once

#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <algorithm>

namespace gearopt::test {

/// A strong linear relief on both gears (Harris): tip relief of `mag_um` from the single/double-contact
/// boundary, root relief of half of it from the other boundary.
inline ReliefDesign strong_relief(const PairGeometry& g, double mag_um) {
    ReliefDesign d;
    d.shape = ReliefShape::linear;
    const double xiB1 = g.B / g.pinion.rb, xiD1 = g.D / g.pinion.rb;
    const double xiB2 = (g.T1T2 - g.D) / g.gear.rb, xiD2 = (g.T1T2 - g.B) / g.gear.rb;  // the gear's own B, D
    d.pinion = {std::max(xiD1, g.roll1.pitch), mag_um, std::min(xiB1, g.roll1.pitch), 0.5 * mag_um};
    d.gear = {std::max(xiD2, g.roll2.pitch), mag_um, std::min(xiB2, g.roll2.pitch), 0.5 * mag_um};
    validate_relief(d, g, "strong_relief");
    return d;
}

}  // namespace gearopt::test

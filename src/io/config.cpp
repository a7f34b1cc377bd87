// Case configuration reader (see the header).
#include <gearopt/io/config.hpp>

#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/io/dynamics_report.hpp>
#include <gearopt/io/optimize_config.hpp>
#include <gearopt/io/output.hpp>
#include <gearopt/io/report.hpp>

#include "json_reports.hpp"
#include "toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace gearopt::io {

namespace {

auto positive = [](double v) { return v > 0; };
auto non_negative = [](double v) { return v >= 0; };

bool known(double v) { return std::isfinite(v); }

/// The profile shift in one of the forms a drawing gives: x·m, x, the tooth thickness on the reference
/// circle, or a span measurement over k teeth (docs/theory.md §2.5). Exactly one. NaN (the
/// problem recorded) when the shift cannot be read, or needs a module or pressure angle that could not.
void read_profile_shift(TableReader& t, const std::string& name, GearInput& g) {
    const char* keys[] = {"addendum_modification_mm", "profile_shift_coefficient", "reference_thickness_mm",
                          "span_measurement_mm"};
    std::string given;
    int n = 0;
    for (const char* k : keys)
        if (t.has(k)) given += std::string(n++ ? ", " : "") + k;
    g.profile_shift_mm = std::nan("");
    if (!t.has("span_measurement_mm") && t.has("span_teeth"))
        t.problem(violation(t.file(), name + ".span_teeth", "(given)",
                            "the rule: span_teeth goes with span_measurement_mm only"));
    if (n != 1) {
        t.problem(t.file() + ": [" + name +
                  "] needs exactly one of addendum_modification_mm (x·m), profile_shift_coefficient (x), "
                  "reference_thickness_mm (s on the reference circle) and span_measurement_mm (W_k, with "
                  "span_teeth) (given: " +
                  (n ? given : std::string("none")) + ")");
        for (const char* k : keys)  // read (and checked) all the same, so they are not unknown keys as well
            if (t.has(k)) (void)t.optional_number(k);
        if (t.has("span_teeth")) (void)t.integer_or("span_teeth", 0);
        return;
    }
    const double m = g.module_mm, alpha = g.pressure_angle_deg * std::numbers::pi / 180.0;
    for (const char* k : keys)
        if (t.has(k)) g.shift_key = k;  // the key named in later messages about the shift
    if (t.has("addendum_modification_mm")) {
        g.profile_shift_mm = t.number(
            "addendum_modification_mm", [](double v) { return std::abs(v) < 1e3; }, "|value| < 1000");
    } else if (t.has("profile_shift_coefficient")) {
        g.profile_shift_mm =
            m * t.number(
                    "profile_shift_coefficient", [](double v) { return std::abs(v) <= 3; }, "-3 <= x <= 3");
    } else if (t.has("reference_thickness_mm")) {
        const double s = t.number("reference_thickness_mm", positive, "reference_thickness_mm > 0");
        if (!known(s) || !known(m) || !known(alpha)) return;
        g.profile_shift_mm = shift_from_thickness_mm(s, m, alpha);
        t.check(std::abs(g.profile_shift_mm / m) <= 3, name + ".reference_thickness_mm", s,
                "the rule: the profile shift it implies, x = " + std::to_string(g.profile_shift_mm / m) +
                    ", must lie in -3 <= x <= 3");
    } else {
        const int z = g.teeth;
        const std::optional<long long> k = t.integer(
            "span_teeth", [z](long long v) { return z <= 0 || (v >= 2 && v < z); }, "2 <= span_teeth < teeth");
        const double w = t.number("span_measurement_mm", positive, "span_measurement_mm > 0");
        if (!k || z <= 0 || !known(w) || !known(m) || !known(alpha)) return;
        g.profile_shift_mm = shift_from_span_mm(w, static_cast<int>(*k), z, m, alpha);
        t.check(std::abs(g.profile_shift_mm / m) <= 3, name + ".span_measurement_mm", w,
                "the rule: the profile shift it implies, x = " + std::to_string(g.profile_shift_mm / m) +
                    ", must lie in -3 <= x <= 3");
        g.span_measurement_mm = w;
        g.span_teeth = static_cast<int>(*k);
    }
}

/// The basic racks of ISO 53:1998 (all α_P = 20°, h_aP = 1.00 m), in hundredths of the module. In the hob
/// model of docs/theory.md §2 the tool's addendum cuts the gear's dedendum: h_a0 = h_fP, tool tip radius =
/// ρ_fP. A length is (hundredths · m)/100, which for a module of few digits is the very double of the decimal
/// a drawing prints (0.38 · 3 mm → 1.14 mm, not 1.1400000000000001).
struct BasicRack {
    const char* name;
    int h_fP, rho_fP;
    double of(int hundredths, double m) const { return hundredths * m / 100.0; }
};
constexpr BasicRack kBasicRacks[] = {
    {"ISO 53 A", 125, 38}, {"ISO 53 B", 125, 30}, {"ISO 53 C", 125, 25}, {"ISO 53 D", 140, 39}};

/// Elastic constants and density of the materials a drawing names (docs/theory.md §2.5 gives the source of
/// each value). E and ν of the metals are those of ISO 6336-2's table of the elasticity factor Z_E.
struct Material {
    const char* name;
    double E_MPa, nu, density_kg_m3;
    bool polymer;
};
constexpr Material kMaterials[] = {{"steel", 206000.0, 0.3, 7850.0, false},
                                   {"cast steel", 202000.0, 0.3, 7850.0, false},
                                   {"nodular cast iron", 173000.0, 0.3, 7100.0, false},
                                   {"grey cast iron", 118000.0, 0.3, 7200.0, false},
                                   {"tin bronze", 113000.0, 0.3, 8800.0, false},
                                   {"cast tin bronze", 103000.0, 0.3, 8800.0, false},
                                   {"aluminium", 70000.0, 0.3, 2700.0, false},
                                   {"POM", 2800.0, 0.35, 1410.0, true},
                                   {"PA66", 3000.0, 0.39, 1140.0, true}};

std::string lower(std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
}

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s.precision(digits);
    s << std::fixed << v;
    return s.str();
}

/// The tip diameter: outer_diameter_mm, else the standard addendum h_aP = m plus the shift,
/// d_a = d + 2m(1 + x) (no tip shortening; the sheet says it was defaulted).
void read_tip(TableReader& t, const std::string& name, GearInput& g) {
    if (t.has("outer_diameter_mm")) {
        g.outer_diameter_mm = t.number("outer_diameter_mm", positive, "outer_diameter_mm > 0");
        return;
    }
    const double m = g.module_mm;
    g.outer_diameter_mm = g.teeth > 0 ? m * g.teeth + 2.0 * m + 2.0 * g.profile_shift_mm : std::nan("");
    if (known(g.outer_diameter_mm))
        g.notes.push_back(name + " tip diameter d_a = d + 2m(1 + x) = " + fixed(g.outer_diameter_mm, 4) +
                          " mm (outer_diameter_mm not given: the standard addendum, no tip shortening)");
}

/// The generating rack (docs/theory.md §2): basic_rack, or the tool's own keys hob_tip_radius_mm and one of
/// hob_addendum_mm and root_diameter_mm. With basic_rack a tool key may be given as well when it agrees with
/// the rack at its printed digits (a drawing states d_f too); the rack's exact value is used.
void read_tool(TableReader& t, const std::string& name, GearInput& g) {
    const double m = g.module_mm;
    const double r = g.teeth > 0 ? m * g.teeth / 2.0 : std::nan("");
    g.hob_addendum_mm = std::nan("");
    g.hob_tip_radius_mm = std::nan("");
    const bool has_root = t.has("root_diameter_mm"), has_hob = t.has("hob_addendum_mm");
    const bool has_rho = t.has("hob_tip_radius_mm");
    if (t.has("basic_rack")) {
        std::vector<std::string> names;
        for (const auto& b : kBasicRacks) names.push_back(b.name);
        const std::string given = t.string("basic_rack", names);
        const BasicRack* rack = nullptr;
        for (const auto& b : kBasicRacks)
            if (given == b.name) rack = &b;
        // Any tool key beside the rack is read as a stated value and must agree with it.
        auto agree = [&](const char* key, double rack_value, const std::string& what) {
            const std::optional<StatedValue> v = t.optional_stated(key, positive, std::string(key) + " > 0");
            if (!v || !rack || !known(rack_value)) return;
            const double tol = v->half_unit * (1 + 1e-9) + 1e-9 * std::abs(rack_value);
            t.check(std::abs(v->value - rack_value) <= tol, name + "." + key, v->value,
                    "the rule: basic_rack = \"" + std::string(rack->name) + "\" gives " + what + " = " +
                        fixed(rack_value, 4) +
                        " mm; give one source of the tool (basic_rack, or hob_tip_radius_mm with "
                        "hob_addendum_mm or root_diameter_mm), or values that agree");
        };
        const double h = rack ? rack->of(rack->h_fP, m) : std::nan("");
        const double rho = rack ? rack->of(rack->rho_fP, m) : std::nan("");
        const double df = 2.0 * (r - h + g.profile_shift_mm);  // r_f = r − h_a0 + x m
        agree("hob_tip_radius_mm", rho, "the tool tip radius rho_fP m");
        agree("hob_addendum_mm", h, "the hob addendum h_fP m");
        agree("root_diameter_mm", df, "the root diameter d - 2(h_fP - x) m");
        if (!rack) return;
        if (known(g.pressure_angle_deg))
            t.check(g.pressure_angle_deg == 20.0, name + ".pressure_angle_deg", g.pressure_angle_deg,
                    "the rule: the ISO 53 basic racks have alpha_P = 20 deg (basic_rack = \"" +
                        std::string(rack->name) + "\"); for another pressure angle give the tool's keys instead");
        g.hob_addendum_mm = h;
        g.hob_tip_radius_mm = rho;
        if (known(df))
            g.notes.push_back(name + " tool from basic_rack = \"" + rack->name +
                              "\" (h_fP = " + fixed(rack->h_fP / 100.0, 2) +
                              " m, rho_fP = " + fixed(rack->rho_fP / 100.0, 2) + " m): hob addendum " + fixed(h, 4) +
                              " mm, tip radius " + fixed(rho, 4) + " mm, root diameter d_f = " + fixed(df, 4) + " mm");
        return;
    }
    if (!has_rho && !has_root && !has_hob) {
        t.problem(t.file() + ": [" + name +
                  "] needs its generating rack: basic_rack = \"ISO 53 A\" (or \"ISO 53 B\", \"ISO 53 C\", \"ISO 53 "
                  "D\"), or hob_tip_radius_mm with one of hob_addendum_mm and root_diameter_mm");
        return;
    }
    g.hob_tip_radius_mm = t.number("hob_tip_radius_mm", non_negative, "hob_tip_radius_mm >= 0");
    if (has_root == has_hob) {
        t.problem(t.file() + ": [" + name + "] needs exactly one of root_diameter_mm and hob_addendum_mm" +
                  (has_root ? " (given: both)" : " (given: none)"));
        if (has_root) {  // read all the same, so neither is reported as an unknown key too
            (void)t.optional_number("root_diameter_mm");
            (void)t.optional_number("hob_addendum_mm");
        }
    } else if (has_root) {
        const double df = t.number("root_diameter_mm", positive, "root_diameter_mm > 0");
        if (known(df) && known(g.outer_diameter_mm))
            t.check(df < g.outer_diameter_mm, name + ".root_diameter_mm", df,
                    "the rule: root_diameter_mm < outer_diameter_mm");
        if (known(df) && known(r) && known(g.profile_shift_mm)) {
            g.hob_addendum_mm = r + g.profile_shift_mm - df / 2.0;  // r_f = r − h_a0 + x m
            if (known(g.hob_tip_radius_mm))
                t.check(g.hob_addendum_mm > g.hob_tip_radius_mm, name + ".root_diameter_mm", df,
                        "the rule: the hob addendum it implies (r + x·m − d_f/2 = " +
                            std::to_string(g.hob_addendum_mm) + " mm) must exceed the hob tip radius");
        }
    } else {
        g.hob_addendum_mm = t.number("hob_addendum_mm", positive, "hob_addendum_mm > 0");
        if (known(g.hob_addendum_mm) && known(g.hob_tip_radius_mm))
            t.check(g.hob_addendum_mm > g.hob_tip_radius_mm, name + ".hob_addendum_mm", g.hob_addendum_mm,
                    "the rule: hob_addendum_mm > hob_tip_radius_mm");
    }
}

/// E, ν and the density: a named material (its table values, each overridden by its own key), or the keys
/// alone; steel when neither names a material nor gives an elastic constant.
void read_material(TableReader& t, const std::string& name, GearInput& g) {
    const bool has_E = t.has("youngs_modulus_MPa"), has_nu = t.has("poisson_ratio");
    const Material* mat = nullptr;
    if (t.has("material")) {
        const std::string given = t.string("material");
        std::string list;
        for (const auto& mt : kMaterials) {
            if (lower(given) == lower(mt.name)) mat = &mt;
            list += (list.empty() ? "\"" : " | \"") + std::string(mt.name) + "\"";
        }
        if (!mat) t.check(false, name + ".material", "\"" + given + "\"", "the rule: must be one of " + list);
    } else if (!has_E && !has_nu) {
        mat = &kMaterials[0];
    } else if (has_E != has_nu) {
        t.problem(t.file() + ": " + name + "." + (has_E ? "poisson_ratio" : "youngs_modulus_MPa") +
                  " is missing (required with " + (has_E ? "youngs_modulus_MPa" : "poisson_ratio") +
                  ": give both elastic constants, or name the material, material = \"steel\", ...; docs/theory.md "
                  "§2.5)");
    }
    g.youngs_modulus_MPa = mat ? mat->E_MPa : std::nan("");
    g.poisson_ratio = mat ? mat->nu : std::nan("");
    if (mat) g.density_kg_m3 = mat->density_kg_m3;
    if (has_E)
        g.youngs_modulus_MPa = t.number(
            "youngs_modulus_MPa", [](double v) { return v >= 100 && v <= 1.2e6; },
            "100 <= youngs_modulus_MPa <= 1.2e6 (soft polymers to diamond)");
    if (has_nu)
        g.poisson_ratio = t.number(
            "poisson_ratio", [](double v) { return v > 0 && v < 0.5; }, "0 < poisson_ratio < 0.5");
    const bool has_rho = t.has("density_kg_m3");
    g.density_kg_m3 = t.number_or(
        "density_kg_m3", g.density_kg_m3, [](double v) { return v >= 500 && v <= 25000; },
        "500 <= density_kg_m3 <= 25000 (kg per cubic metre; steel 7850)");
    if (mat && (!has_E || !has_nu || !has_rho))
        g.notes.push_back(name + " material " + mat->name +
                          (t.has("material") ? "" : " (the default: no material and no elastic constants given)") +
                          ": E = " + fixed(g.youngs_modulus_MPa, 0) + " MPa, nu = " + fixed(g.poisson_ratio, 3) +
                          ", density " + fixed(g.density_kg_m3, 0) + " kg/m^3" +
                          (has_E || has_nu || has_rho ? " (the keys given override the table)" : "") +
                          (mat->polymer ? "; a polymer's modulus is a short-term value at 23 C and falls with "
                                          "temperature, moisture and time: give youngs_modulus_MPa for the "
                                          "operating state"
                                        : ""));
}

/// One gear. Every problem is recorded (TableReader's Problems) and the reading goes on; a check that needs
/// a value which could not be read is left out (its own problem is already recorded).
GearInput read_gear(TableReader t, const std::string& name) {
    GearInput g;
    g.name = name;
    g.teeth = static_cast<int>(t.integer(
                                    "teeth", [](long long v) { return v >= 5 && v <= 1000; }, "5 <= teeth <= 1000")
                                   .value_or(0));
    // Hard limits (docs/theory.md §14): outside them the model is meaningless, not merely inaccurate.
    g.module_mm = t.number(
        "module_mm", [](double v) { return v >= 0.01 && v <= 100; }, "0.01 <= module_mm <= 100");
    // An ISO 53 basic rack has α_P = 20°: with basic_rack the pressure angle may be left out.
    g.pressure_angle_deg =
        t.has("basic_rack") && !t.has("pressure_angle_deg")
            ? 20.0
            : t.number(
                  "pressure_angle_deg", [](double v) { return v >= 10 && v <= 35; }, "10 <= pressure_angle_deg <= 35");
    read_profile_shift(t, name, g);
    const double m = g.module_mm;
    g.face_width_mm = t.number(
        "face_width_mm", [m](double v) { return !known(m) || (v >= 0.01 * m && v <= 1000 * m); },
        "0.01 module_mm <= face_width_mm <= 1000 module_mm");
    read_tip(t, name, g);
    read_tool(t, name, g);
    g.inner_diameter_mm = t.number("inner_diameter_mm", positive, "inner_diameter_mm > 0");
    read_material(t, name, g);
    g.inertia_kgm2 = t.optional_number("inertia_kgm2", positive, "inertia_kgm2 > 0");
    g.mass_kg = t.optional_number("mass_kg", positive, "mass_kg > 0");
    g.stated_thickness_mm = t.optional_stated("thickness_mm", positive, "thickness_mm > 0");
    g.stated_base_radius_mm = t.optional_stated("base_radius_mm", positive, "base_radius_mm > 0");
    g.stated_pitch_radius_mm = t.optional_stated("pitch_radius_mm", positive, "pitch_radius_mm > 0");
    if (known(g.inner_diameter_mm) && known(g.outer_diameter_mm))
        t.check(g.inner_diameter_mm < g.outer_diameter_mm, name + ".inner_diameter_mm", g.inner_diameter_mm,
                "the rule: inner_diameter_mm < outer_diameter_mm");
    t.finish();
    return g;
}

/// The keys of one start in its three forms: roll angle, length on the line of action, diameter.
struct StartKeys {
    const char *roll, *length, *diameter;
};
constexpr StartKeys kTipKeys{"tip_start_roll_deg", "tip_length_mm", "tip_start_diameter_mm"};
constexpr StartKeys kRootKeys{"root_start_roll_deg", "root_length_mm", "root_start_diameter_mm"};

const char* key_of(const StartKeys& k, StartForm f) {
    return f == StartForm::roll_deg ? k.roll : f == StartForm::length_mm ? k.length : k.diameter;
}

/// The start in one of its three forms; `has` and `get` read the file's table, `report` takes a problem
/// (throws, or records it: then the start's value is NaN). More than one form is a problem; none is one
/// when `required`, else nothing (the start follows from the magnitude: resolve_relief).
template <class Has, class Get, class Report>
std::optional<ReliefStart> read_start(const StartKeys& k, const std::string& file, const std::string& table, Has has,
                                      Get get, Report report, bool required) {
    const StartForm forms[3] = {StartForm::roll_deg, StartForm::length_mm, StartForm::diameter_mm};
    std::string given;
    int n = 0;
    ReliefStart s;
    for (StartForm f : forms)
        if (has(key_of(k, f))) {
            given += std::string(n++ ? ", " : "") + key_of(k, f);
            s.form = f;
        }
    if (n == 0 && !required) return std::nullopt;
    if (n != 1) {
        report(file + ": [" + table + "] needs " + (required ? "exactly" : "at most") + " one of " + k.roll + ", " +
               k.length + " and " + k.diameter + " (given: " + (n ? given : std::string("none")) + ")");
        for (StartForm f : forms)  // read all the same, so none is reported as an unknown key too
            if (has(key_of(k, f))) (void)get(key_of(k, f));
        s.value = std::nan("");
        return s;
    }
    s.value = get(key_of(k, s.form));
    return s;
}

/// One flank as a drawing gives it: each magnitude (0 when absent) with its start in one of three forms, or
/// without a start (a zero magnitude needs none; a nonzero one starts where Harris's long relief does).
FlankReliefInput read_flank(TableReader t, const std::string& table) {
    FlankReliefInput f;
    auto has = [&](const char* key) { return t.has(key); };
    auto get = [&](const char* key) { return t.number(key, non_negative, std::string(key) + " >= 0"); };
    auto report = [&](const std::string& line) { t.problem(line); };
    const char* rule = " >= 0 (a negative relief is excess material)";
    for (const bool tip : {true, false}) {
        const StartKeys& keys = tip ? kTipKeys : kRootKeys;
        const std::string mag = tip ? "tip_mag_um" : "root_mag_um";
        std::optional<ReliefStart>& start = tip ? f.tip : f.root;
        double& value = tip ? f.tip_mag_um : f.root_mag_um;
        start = read_start(keys, t.file(), table, has, get, report, false);
        value = t.number_or(mag, 0.0, non_negative, mag + rule);
        if (start && !t.has(mag))
            t.problem(violation(t.file(), table + "." + key_of(keys, start->form), start->value,
                                "the rule: a start goes with its magnitude: " + mag + " is missing"));
    }
    // Derived values (echoed by every output), accepted for result files: root_end_roll_deg (start of active
    // profile) and tip_roll_deg.
    t.optional_number("root_end_roll_deg");
    t.optional_number("tip_roll_deg");
    t.finish();
    return f;
}

/// Checks a start given as a length or a diameter against its range in that unit and converts it.
double resolve_start(const ReliefStart& s, bool tip, const GearGeometry& gg, const RollAngles& ra,
                     const std::string& where, const std::string& table) {
    const StartKeys& k = tip ? kTipKeys : kRootKeys;
    const std::string key = table + "." + key_of(k, s.form);
    constexpr double tol = 1e-9;
    auto check = [&](double lo, double hi, const char* what) {
        std::ostringstream r;
        r.precision(9);
        r << "the allowed range [" << lo << ", " << hi << "] mm (" << what << ")";
        require(s.value >= lo - tol && s.value <= hi + tol, where, key, s.value, r.str());
    };
    const double d_pitch = 2.0 * gg.radius_at_roll(ra.pitch);
    if (s.form == StartForm::length_mm)
        check(0.0, gg.rb * (tip ? ra.tip - ra.pitch : ra.pitch - ra.sap),
              tip ? "on the line of action from the tip to the operating pitch point"
                  : "on the line of action from the start of active profile to the operating pitch point");
    if (s.form == StartForm::diameter_mm) {
        if (tip)
            check(d_pitch, 2.0 * gg.radius_at_roll(ra.tip), "from the operating pitch diameter to the tip diameter");
        else
            check(2.0 * gg.radius_at_roll(ra.sap), d_pitch,
                  "from the start of active profile to the operating pitch diameter");
    }
    return start_roll(s, tip, gg, ra);
}

/// The start of a relief given by its magnitude alone: at the pitch point for a zero magnitude (nothing is
/// removed), else Harris's long relief from the boundary of single tooth contact on that flank
/// (single_contact_roll), moved to the operating pitch point, with a note, where that boundary lies beyond
/// it (the relief range ends there). A pair with ε_α >= 2 has no such boundary: refused.
double default_start(double mag_um, bool tip, int k, const PairGeometry& g, const std::string& where,
                     const std::string& table, std::vector<std::string>* notes) {
    const RollAngles& ra = k == 0 ? g.roll1 : g.roll2;
    const GearGeometry& gg = k == 0 ? g.pinion : g.gear;
    if (mag_um == 0.0) return ra.pitch;
    const std::string key = table + (tip ? ".tip_mag_um" : ".root_mag_um");
    require(g.contact_ratio < 2.0, where, key, mag_um,
            "the rule: a relief given by its magnitude alone starts at the boundary of single tooth contact, which "
            "a pair with contact ratio " +
                fixed(g.contact_ratio, 4) + " >= 2 does not have: give its start (" +
                (tip ? "tip_start_roll_deg, tip_length_mm or tip_start_diameter_mm"
                     : "root_start_roll_deg, root_length_mm or root_start_diameter_mm") +
                ")");
    const double xi = single_contact_roll(g, k, tip);
    const bool beyond = tip ? xi < ra.pitch : xi > ra.pitch;
    const double start = beyond ? ra.pitch : xi;
    // The pinion's tip meets single contact at path point D, its root at B; the gear's tip at B, its root at D.
    const char* point = (k == 0) == tip ? "D" : "B";
    const double L = tip ? gg.rb * (ra.tip - start) : gg.rb * (start - ra.sap);
    std::string note = table + (tip ? " tip relief starts at the highest" : " root relief starts at the lowest") +
                       " point of single tooth contact (path point " + point + "): roll " + fixed(xi * kDegPerRad, 4) +
                       " deg";
    if (beyond)
        note += ", beyond the operating pitch point (" + fixed(ra.pitch * kDegPerRad, 4) +
                " deg), where the relief range ends: it starts there";
    note += std::string(", ") + (tip ? "L_Ca" : "L_Cf") + " = " + fixed(L, 4) +
            " mm, d = " + fixed(2.0 * gg.radius_at_roll(start), 4) + " mm (no start given: Harris's long relief)";
    if (notes) notes->push_back(note);
    return start;
}

/// Unequal face widths are refused: the 2D model has one width for the contact and both bodies, and the
/// overhang of a wider gear stiffens its body by an amount a plane model cannot give.
void check_blanks(const PairInput& p, const std::string& path) {
    require(p.pinion.face_width_mm == p.gear.face_width_mm, path, "gear.face_width_mm", p.gear.face_width_mm,
            "the rule: must equal pinion.face_width_mm = " + std::to_string(p.pinion.face_width_mm) +
                ": unequal face widths are not modelled (the plane-strain model has one width for the contact and "
                "both bodies, and a wider gear's overhang stiffens its body by an amount it cannot give); give both "
                "gears the common (contact) width");
}

/// The anvils of a span measurement must touch the involute, between the form and the tip circles.
void check_span(const GearInput& in, const GearGeometry& g, const std::string& path) {
    if (!in.span_measurement_mm) return;
    const double rM = span_contact_radius_mm(*in.span_measurement_mm, g.rb);
    std::ostringstream r;
    r.precision(6);
    r << "the rule: the anvils over " << in.span_teeth << " teeth touch the flanks at r = " << rM
      << " mm, which must lie on the involute, between the form circle r_Ff = " << g.r_form
      << " mm and the tip circle r_a = " << g.ra << " mm (choose another span_teeth)";
    require(rM >= g.r_form && rM <= g.ra, path, in.name + ".span_measurement_mm", *in.span_measurement_mm, r.str());
}
}  // namespace

const std::vector<std::string>& known_sections() {
    static const std::vector<std::string> s{"case",   "pair",     "pinion",     "gear",        "relief",
                                            "fem",    "contact",  "optimizer",  "surrogate",   "polish",
                                            "robust", "dynamics", "load_range", "design_space"};
    return s;
}

ReliefInput read_relief(TableReader& t) {
    ReliefInput r;
    r.given = true;
    // A drawing's relief is linear unless it says otherwise; a flank without a table is unmodified.
    r.shape = t.string_or("type", "linear", {"linear", "parabolic"}) == "linear" ? ReliefShape::linear
                                                                                 : ReliefShape::parabolic;
    static const toml::table none;
    r.pinion =
        read_flank(t.optional_table("pinion").value_or(TableReader(t.file(), none, t.key_path("pinion"), t.problems())),
                   t.key_path("pinion"));
    r.gear =
        read_flank(t.optional_table("gear").value_or(TableReader(t.file(), none, t.key_path("gear"), t.problems())),
                   t.key_path("gear"));
    t.finish();
    return r;
}

std::vector<ConfigKey> record_config_keys(const std::function<void()>& read) {
    std::vector<ConfigKey> keys;
    std::vector<ConfigKey>*& recorder = config_key_recorder();
    std::vector<ConfigKey>* outer = recorder;
    recorder = &keys;
    try {
        read();
    } catch (const InputError&) {  // an incomplete file: what was looked up until then counts
    } catch (...) {
        recorder = outer;
        throw;
    }
    recorder = outer;
    return keys;
}

std::string case_context(const CaseConfig& config, double torque_Nmm) {
    const std::string name =
        config.title.empty() ? std::filesystem::path(config.path).filename().string() : config.title;
    char t[64];
    std::snprintf(t, sizeof t, "%.6g", 1e-3 * torque_Nmm);
    return name + " — T = " + t + " N·m";
}

Case load_case(const std::string& path) {
    Case c;
    c.config.path = path;
    auto document = std::make_shared<TomlDocument>(TomlDocument{parse_toml_file(path)});
    c.config.document = document;
    // Every problem of the file is collected and reported at once, one line each (Problems).
    Problems problems;
    TableReader root(path, document->table, "", &problems);
    const std::set<std::string> sections(known_sections().begin(), known_sections().end());
    for (const auto& [k, v] : document->table) {
        const std::string key(k.str());
        if (!sections.count(key)) {
            const auto near = nearest_key(key, sections);
            problems.add(violation(path, key, v.is_table() ? "(a table)" : "(a value)",
                                   "the rule: unknown section (" + (near ? "did you mean [" + *near + "]? " : "") +
                                       "known: case, pair, pinion, gear, relief, fem, contact, optimizer, "
                                       "surrogate, polish, robust, dynamics, load_range, design_space)"));
        }
    }
    if (auto t = root.optional_table("case")) {
        c.config.title = t->string_or("title", "");
        t->string_or("description", "");
        t->finish();
    }
    {
        TableReader t = root.table("pair");
        PairInput& p = c.config.pair;
        p.centre_distance_mm = t.number("centre_distance_mm", positive, "centre_distance_mm > 0");
        p.torque_Nmm = t.number("torque_Nmm", positive, "torque_Nmm > 0 (the STE and the mesh stiffness need a load)");
        p.damping_ratio = t.number_or(
            "damping_ratio", 0.01, [](double v) { return v >= 0 && v < 1; }, "0 <= damping_ratio < 1");
        p.stated_backlash_mm = t.optional_stated("backlash_mm", non_negative, "backlash_mm >= 0");
        p.stated_backlash_loa_mm = t.optional_stated("backlash_line_of_action_mm", non_negative, ">= 0");
        p.backside_phase_rad = t.optional_number("backside_stiffness_phase_rad");
        p.stated_transmission_ratio = t.optional_stated("transmission_ratio", positive, "transmission_ratio > 0");
        p.stated_contact_ratio = t.optional_stated("contact_ratio", positive, "contact_ratio > 0");
        t.finish();
    }
    c.config.pair.pinion = read_gear(root.table("pinion"), "pinion");
    c.config.pair.gear = read_gear(root.table("gear"), "gear");
    if (auto t = root.optional_table("relief")) c.config.relief = read_relief(*t);
    // Stage sections are read by the stage that uses them, and checked below for every command. (Every
    // top-level key is a known section, read here, or reported above: no root.finish().)
    for (const auto& s : known_sections())
        if (root.has(s)) (void)root.optional_table(s);

    // The pair's geometry needs every value of the gears: derived only from a clean reading.
    if (problems.empty())
        collect(&problems, [&] {
            check_blanks(c.config.pair, path);
            c.geometry = make_pair_geometry(c.config.pair, path);
            check_span(c.config.pair.pinion, c.geometry.pinion, path);
            check_span(c.config.pair.gear, c.geometry.gear, path);
            if (c.config.relief.given) {
                c.relief = resolve_relief(c.config.relief, c.geometry, path, &c.geometry.notes);
                for (auto& w : relief_warnings(c.relief, c.geometry, "relief"))
                    c.geometry.warnings.push_back(std::move(w));
            } else {
                c.relief = no_relief(c.geometry);
            }
        });
    validate_stage_sections(c.config, &problems);
    problems.throw_if_any();
    return c;
}

void validate_stage_sections(const CaseConfig& config, Problems* problems) {
    // Every reader checks its keys (unknown, type, range, cross-checks); the values are discarded here.
    collect(problems, [&] { (void)read_evaluator_settings(config, problems); });
    collect(problems, [&] { (void)read_optimize_settings(config, problems); });
    collect(problems, [&] { (void)read_design_space(config, problems); });
    collect(problems, [&] { (void)read_dynamics_settings(config, problems); });
}

ReliefDesign resolve_relief(const ReliefInput& r, const PairGeometry& g, const std::string& where,
                            std::vector<std::string>* notes) {
    ReliefDesign d;
    d.shape = r.shape;
    for (int k = 0; k < 2; ++k) {
        const FlankReliefInput& in = k == 0 ? r.pinion : r.gear;
        const GearGeometry& gg = k == 0 ? g.pinion : g.gear;
        const RollAngles& ra = k == 0 ? g.roll1 : g.roll2;
        const std::string table = k == 0 ? "relief.pinion" : "relief.gear";
        FlankRelief& f = k == 0 ? d.pinion : d.gear;
        f.tip_start_roll = in.tip ? resolve_start(*in.tip, true, gg, ra, where, table)
                                  : default_start(in.tip_mag_um, true, k, g, where, table, notes);
        f.tip_mag_um = in.tip_mag_um;
        f.root_start_roll = in.root ? resolve_start(*in.root, false, gg, ra, where, table)
                                    : default_start(in.root_mag_um, false, k, g, where, table, notes);
        f.root_mag_um = in.root_mag_um;
    }
    validate_relief(d, g, where);
    return d;
}

nlohmann::json read_json_file(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": file not found (or not a file)");
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot read the file");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
    }
}

namespace {
// Every number of the config's geometry_json must be in the result's "geometry" (relative 1e-6): a
// result of another pair (teeth, module, shift, radii, centre distance ...) is refused.
void compare_geometry(const nlohmann::json& expected, const nlohmann::json& got, const std::string& key,
                      const std::string& result_path, const std::string& config_path) {
    if (expected.is_object()) {
        for (const auto& [k, v] : expected.items()) {
            const std::string sub = key + "." + k;
            if (!got.is_object() || !got.contains(k)) {
                if (v.is_number() || v.is_object())
                    throw input_error(
                        result_path, sub, "(missing)",
                        "the rule: the result must record the geometry of the gear pair of " + config_path);
                continue;
            }
            compare_geometry(v, got[k], sub, result_path, config_path);
        }
    } else if (expected.is_number()) {
        const double a = expected.get<double>();
        const double b = got.is_number() ? got.get<double>() : std::nan("");
        if (!(std::abs(a - b) <= 1e-6 * std::max({1.0, std::abs(a), std::abs(b)})))
            throw input_error(result_path, key, got.is_null() ? std::string("(missing)") : got.dump(),
                              "the rule: the result must come from the gear pair of " + config_path +
                                  ", but the config has " + num(a, 10));
    }
}

/// Refuses a result.json whose recorded geometry is not that of `g` (the pair of `config_path`), naming
/// the first differing quantity; the identifying numbers are compared first, for the clearest message.
void check_same_pair(const nlohmann::json& result, const PairGeometry& g, const std::string& result_path,
                     const std::string& config_path) {
    if (!result.contains("geometry"))
        throw InputError(result_path +
                         ": geometry is missing (expected the result.json of gearopt optimize; a "
                         "hand-written relief goes into a TOML file with a [relief] table)");
    const nlohmann::json& got = result["geometry"];
    if (!got.is_object())
        throw input_error(result_path, "geometry", got.dump(),
                          "the rule: must be the object with the gear pair's geometry that gearopt optimize records");
    const nlohmann::json expected = geometry_json(g);
    for (const char* gear : {"pinion", "gear"})
        for (const char* k : {"teeth", "module_mm", "profile_shift_coefficient"})
            if (expected[gear].contains(k)) {
                const nlohmann::json none;
                const nlohmann::json& side = got.contains(gear) ? got[gear] : none;
                compare_geometry(expected[gear][k], side.is_object() && side.contains(k) ? side[k] : none,
                                 std::string("geometry.") + gear + "." + k, result_path, config_path);
            }
    compare_geometry(expected, got, "geometry", result_path, config_path);
}

ReliefDesign relief_of_result(const std::string& path, const PairGeometry& geometry, const std::string& config_path) {
    const nlohmann::json j = read_json_file(path);
    if (!j.is_object() || !j.contains("relief") || !j["relief"].is_object())
        throw InputError(path + ": relief is missing (expected the result.json of gearopt optimize)");
    check_same_pair(j, geometry, path, config_path);
    const auto& r = j["relief"];
    auto number = [&](const nlohmann::json& o, const std::string& gear, const char* key) {
        if (!o.is_object() || !o.contains(key) || !o[key].is_number())
            throw InputError(path + ": relief." + gear + "." + key + " is missing or not a number");
        return o[key].get<double>();
    };
    const nlohmann::json type = r.contains("type") ? r["type"] : nlohmann::json();
    if (!type.is_string() || (type != "linear" && type != "parabolic"))
        throw input_error(path, "relief.type", type.dump(), "the rule: must be \"linear\" or \"parabolic\"");
    ReliefInput ri;
    ri.shape = type == "linear" ? ReliefShape::linear : ReliefShape::parabolic;
    for (int k = 0; k < 2; ++k) {
        const std::string gear = k == 0 ? "pinion" : "gear";
        if (!r.contains(gear)) throw InputError(path + ": relief." + gear + " is missing");
        const auto& o = r[gear];
        FlankReliefInput& f = k == 0 ? ri.pinion : ri.gear;
        // A result file echoes every start in all three forms; the roll angle is the one read then.
        auto start = [&](const StartKeys& keys) {
            if (o.is_object() && o.contains(keys.roll))
                return ReliefStart{StartForm::roll_deg, number(o, gear, keys.roll)};
            return *read_start(
                keys, path, "relief." + gear, [&](const char* key) { return o.is_object() && o.contains(key); },
                [&](const char* key) { return number(o, gear, key); },
                [](const std::string& line) { throw InputError(line); }, true);
        };
        f.tip = start(kTipKeys);
        f.tip_mag_um = number(o, gear, "tip_mag_um");
        f.root = start(kRootKeys);
        f.root_mag_um = number(o, gear, "root_mag_um");
    }
    ReliefDesign d = resolve_relief(ri, geometry, path);
    return d;
}
}  // namespace

ReliefDesign load_relief_file(const std::string& path, const PairGeometry& geometry, const std::string& config_path,
                              std::vector<std::string>* notes) {
    ReliefDesign d;
    const bool is_json = path.size() >= 5 && path.substr(path.size() - 5) == ".json";
    if (is_json) {
        d = relief_of_result(path, geometry, config_path);
    } else {
        toml::table doc = parse_toml_file(path);
        Problems problems;
        TableReader root(path, doc, "", &problems);
        TableReader t = root.table("relief");
        ReliefInput ri = read_relief(t);
        root.finish();
        problems.throw_if_any();
        d = resolve_relief(ri, geometry, path, notes);
    }
    return d;
}

}  // namespace gearopt::io

namespace gearopt::io {

contact::EvaluatorSettings read_evaluator_settings(const CaseConfig& config, Problems* problems) {
    contact::EvaluatorSettings s;
    const std::string& f = config.path;
    if (const toml::table* t = document_of(config)["fem"].as_table()) {
        TableReader r(f, *t, "fem", problems);
        auto count = [&](const char* key, int fallback) {
            return static_cast<int>(r.integer_or(
                key, fallback, [](long long v) { return v >= 1 && v <= 400; }, "1 <= count <= 400"));
        };
        s.mesh.teeth = count("teeth", s.mesh.teeth);
        s.mesh.across = count("across_elements", s.mesh.across);
        s.mesh.flank = count("flank_elements", s.mesh.flank);
        s.mesh.fillet = count("fillet_elements", s.mesh.fillet);
        s.mesh.foot = count("foot_elements", s.mesh.foot);
        s.mesh.root = count("root_elements", s.mesh.root);
        s.mesh.rim = count("rim_elements", s.mesh.rim);
        s.mesh.flank_grading = r.number_or("flank_grading", s.mesh.flank_grading);
        s.mesh.refinement = r.number_or("refinement", s.mesh.refinement);
        s.compliance.samples = count("flank_samples", s.compliance.samples);
        s.compliance.reference_depth_mm = r.optional_number("reference_depth_mm");  // default: module / 3
        s.compliance.load_half_width_mm = r.optional_number("load_half_width_mm");  // default: module / 12
        s.compliance.max_offset = count("neighbour_teeth", s.compliance.max_offset);
        s.use_cache = r.boolean_or("cache", s.use_cache);
        r.finish();
    }
    if (const toml::table* t = document_of(config)["contact"].as_table()) {
        TableReader r(f, *t, "contact", problems);
        s.contact.positions = static_cast<int>(r.integer_or("positions", s.contact.positions));
        s.contact.tip_edge_radius_mm = r.optional_number("tip_edge_radius_mm");  // default: module / 15
        s.contact.max_rigid_gap_mm = r.optional_number("max_rigid_gap_mm");      // default: module / 6
        r.finish();
    }
    // The module-scaled limits need the module: without it (a problem already recorded) they wait.
    const double m = config.pair.pinion.module_mm;
    collect(problems, [&] { s.mesh.validate(f, std::min(config.pair.pinion.teeth, config.pair.gear.teeth)); });
    if (std::isfinite(m)) {
        collect(problems, [&] { s.compliance.validate(f, m); });
        collect(problems, [&] { s.contact.validate(f, m); });
    }
    return s;
}

}  // namespace gearopt::io

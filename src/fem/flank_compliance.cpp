// Flank compliance of a gear body by FE (see the header).
#include <gearopt/fem/flank_compliance.hpp>
#include <gearopt/common/units.hpp>

#include <gearopt/common/error.hpp>
#include <gearopt/fem/assembly.hpp>
#include <gearopt/fem/cholmod_factor.hpp>
#include <gearopt/fem/dof_map.hpp>
#include <gearopt/fem/point_locator.hpp>
#include <gearopt/geometry/profile.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace gearopt::fem {

namespace {
constexpr const char* kCacheMagic = "gearopt-compliance-v1";

/// Catmull–Rom weights on a uniform grid 0..n−1 at coordinate t (clamped); ghost points beyond the
/// ends are linear extrapolations, folded into the real ones.
void cubic_weights(double t, int n, int idx[4], double w[4]) {
    t = std::clamp(t, 0.0, double(n - 1));
    int i = std::min(static_cast<int>(std::floor(t)), n - 2);
    const double u = t - i, u2 = u * u, u3 = u2 * u;
    double ww[4] = {(-u3 + 2 * u2 - u) / 2, (3 * u3 - 5 * u2 + 2) / 2, (-3 * u3 + 4 * u2 + u) / 2, (u3 - u2) / 2};
    for (int m = 0; m < 4; ++m) idx[m] = i - 1 + m, w[m] = ww[m];
    if (idx[0] < 0) {  // p_{-1} = 2 p_0 − p_1
        w[1] += 2 * w[0];
        w[2] -= w[0];
        w[0] = 0;
        idx[0] = 0;
    }
    if (idx[3] > n - 1) {  // p_n = 2 p_{n−1} − p_{n−2}
        w[2] += 2 * w[3];
        w[1] -= w[3];
        w[3] = 0;
        idx[3] = n - 1;
    }
}

std::uint64_t fnv1a(const void* data, size_t n, std::uint64_t h = 1469598103934665603ULL) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
    return h;
}


// ---- binary cache -------------------------------------------------------------------------------
struct Writer {
    std::string bytes;
    void raw(const void* p, size_t n) { bytes.append(static_cast<const char*>(p), n); }
    void i64(std::int64_t v) { raw(&v, sizeof v); }
    void f64(double v) { raw(&v, sizeof v); }
    void mat(const Eigen::MatrixXd& m) {
        i64(m.rows());
        i64(m.cols());
        raw(m.data(), sizeof(double) * m.size());
    }
};
struct Reader {
    const std::string& bytes;
    size_t pos = 0;
    bool ok = true;
    void raw(void* p, size_t n) {
        if (pos + n > bytes.size()) {
            ok = false;
            return;
        }
        std::memcpy(p, bytes.data() + pos, n);
        pos += n;
    }
    std::int64_t i64() {
        std::int64_t v = 0;
        raw(&v, sizeof v);
        return v;
    }
    double f64() {
        double v = 0;
        raw(&v, sizeof v);
        return v;
    }
    Eigen::MatrixXd mat() {
        const auto r = i64(), c = i64();
        if (!ok || r < 0 || c < 0 || r * c > 100000000) {
            ok = false;
            return {};
        }
        Eigen::MatrixXd m(r, c);
        raw(m.data(), sizeof(double) * m.size());
        return m;
    }
};

std::string serialise(const FlankCompliance& c) {
    Writer w;
    w.i64(c.z);
    w.i64(c.max_offset);
    w.f64(c.depth);
    w.f64(c.load_half_width);
    w.i64(static_cast<std::int64_t>(c.roll.size()));
    for (double r : c.roll) w.f64(r);
    w.f64(c.tip_corner.x());
    w.f64(c.tip_corner.y());
    for (size_t k = 0; k < c.nn.size(); ++k) {
        w.mat(c.nn[k]);
        w.mat(c.flank_from_tip[k]);
        w.mat(c.tip_from_flank[k]);
        w.mat(c.tip_from_tip[k]);
    }
    w.i64(c.dofs);
    w.i64(c.elements);
    return w.bytes;
}

bool deserialise(const std::string& bytes, FlankCompliance& c) {
    Reader r{bytes};
    c.z = static_cast<int>(r.i64());
    c.max_offset = static_cast<int>(r.i64());
    c.depth = r.f64();
    c.load_half_width = r.f64();
    const auto n = r.i64();
    if (!r.ok || n < 4 || n > 10000 || c.max_offset < 0 || c.max_offset > 50) return false;
    c.roll.resize(n);
    for (auto& x : c.roll) x = r.f64();
    c.tip_corner.x() = r.f64();
    c.tip_corner.y() = r.f64();
    const int offsets = 2 * c.max_offset + 1;
    c.nn.resize(offsets);
    c.flank_from_tip.resize(offsets);
    c.tip_from_flank.resize(offsets);
    c.tip_from_tip.resize(offsets);
    for (int k = 0; k < offsets; ++k) {
        c.nn[k] = r.mat();
        c.flank_from_tip[k] = r.mat();
        c.tip_from_flank[k] = r.mat();
        const Eigen::MatrixXd t = r.mat();
        if (!r.ok || t.rows() != 2 || t.cols() != 2 || c.nn[k].rows() != n || c.nn[k].cols() != n ||
            c.flank_from_tip[k].rows() != n || c.flank_from_tip[k].cols() != 2 || c.tip_from_flank[k].rows() != 2 ||
            c.tip_from_flank[k].cols() != n)
            return false;
        c.tip_from_tip[k] = t;
    }
    c.dofs = static_cast<int>(r.i64());
    c.elements = static_cast<int>(r.i64());
    return r.ok && r.pos == bytes.size();
}

std::filesystem::path cache_file(const std::string& dir, const std::string& key) {
    char name[64];
    std::snprintf(name, sizeof name, "compliance-%016llx.bin", static_cast<unsigned long long>(fnv1a(key.data(), key.size())));
    return std::filesystem::path(dir) / name;
}

/// Loads a cache file; false (never an exception) if it is missing, stale or corrupt.
bool load_cache(const std::filesystem::path& file, const std::string& key, FlankCompliance& out) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return false;
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // layout: magic \n key \n u64 payload-size, payload, u64 checksum
    const std::string head = std::string(kCacheMagic) + "\n" + key + "\n";
    if (all.size() < head.size() + 16 || all.compare(0, head.size(), head) != 0) return false;
    std::uint64_t size = 0, sum = 0;
    std::memcpy(&size, all.data() + head.size(), 8);
    if (all.size() != head.size() + 16 + size) return false;
    const std::string payload = all.substr(head.size() + 8, size);
    std::memcpy(&sum, all.data() + head.size() + 8 + size, 8);
    if (fnv1a(payload.data(), payload.size()) != sum) return false;
    return deserialise(payload, out);
}

void store_cache(const std::filesystem::path& file, const std::string& key, const FlankCompliance& c) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    const std::string payload = serialise(c);
    const std::uint64_t size = payload.size(), sum = fnv1a(payload.data(), payload.size());
    std::filesystem::path tmp = file;
    tmp += ".tmp" + std::to_string(std::rand());
    {
        std::ofstream out(tmp, std::ios::binary);
        out << kCacheMagic << "\n" << key << "\n";
        out.write(reinterpret_cast<const char*>(&size), 8);
        out << payload;
        out.write(reinterpret_cast<const char*>(&sum), 8);
        if (!out) return;  // a cache that cannot be written is only slower next time
    }
    std::filesystem::rename(tmp, file, ec);
}
}  // namespace

void ComplianceSettings::validate(const std::string& where) const {
    require(samples >= 8 && samples <= 400, where, "fem.samples", samples, "the rule: 8 <= samples <= 400");
    require(reference_depth_mm > 0 && reference_depth_mm <= 5, where, "fem.reference_depth_mm", reference_depth_mm,
            "the rule: 0 < depth <= 5 mm");
    require(load_half_width_mm > 0 && load_half_width_mm <= 2, where, "fem.load_half_width_mm", load_half_width_mm,
            "the rule: 0 < a_ref <= 2 mm");
    require(max_offset >= 1 && max_offset <= 5, where, "fem.max_offset", max_offset, "the rule: 1 <= offset <= 5");
}

double FlankCompliance::grid_coordinate(double xi) const {
    const double a = roll.front() * roll.front(), b = roll.back() * roll.back();
    return (xi * xi - a) / (b - a) * (static_cast<double>(roll.size()) - 1);
}

double FlankCompliance::normal(int k, double xi_read, double xi_load) const {
    const Eigen::MatrixXd& m = nn.at(k + max_offset);
    const int n = static_cast<int>(roll.size());
    int ir[4], il[4];
    double wr[4], wl[4];
    cubic_weights(grid_coordinate(xi_read), n, ir, wr);
    if (k == 0) {  // only the diagonal exists physically; interpolate along it
        double v = 0;
        for (int a = 0; a < 4; ++a) v += wr[a] * m(ir[a], ir[a]);
        return v;
    }
    cubic_weights(grid_coordinate(xi_load), n, il, wl);
    double v = 0;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) v += wr[a] * wl[b] * m(ir[a], il[b]);
    return v;
}

double FlankCompliance::flank_per_tip(int k, double xi_read, const Eigen::Vector2d& dir) const {
    const Eigen::MatrixXd& m = flank_from_tip.at(k + max_offset);
    int ir[4];
    double wr[4];
    cubic_weights(grid_coordinate(xi_read), static_cast<int>(roll.size()), ir, wr);
    double v = 0;
    for (int a = 0; a < 4; ++a) v += wr[a] * (m(ir[a], 0) * dir.x() + m(ir[a], 1) * dir.y());
    return v;
}

double FlankCompliance::tip_per_flank(int k, const Eigen::Vector2d& dir_k, double xi_load) const {
    const Eigen::MatrixXd& m = tip_from_flank.at(k + max_offset);
    int il[4];
    double wl[4];
    cubic_weights(grid_coordinate(xi_load), static_cast<int>(roll.size()), il, wl);
    double v = 0;
    for (int b = 0; b < 4; ++b) v += wl[b] * (dir_k.x() * m(0, il[b]) + dir_k.y() * m(1, il[b]));
    return v;
}

double FlankCompliance::tip_per_tip(int k, const Eigen::Vector2d& dir_k, const Eigen::Vector2d& dir_0) const {
    return dir_k.dot(tip_from_tip.at(k + max_offset) * dir_0);
}

std::string compliance_cache_key(const GearGeometry& g, const GearMeshSettings& m, const ComplianceSettings& s) {
    std::ostringstream k;
    k.precision(17);
    k << "model=" << kCacheMagic << " gearopt=" << GEAROPT_VERSION << " z=" << g.z << " m=" << g.m << " alpha=" << g.alpha << " x=" << g.x << " ra=" << g.ra << " rf=" << g.rf
      << " rin=" << g.r_inner << " h_a0=" << g.h_a0 << " rho=" << g.rho << " s=" << g.s << " E=" << g.E << " nu=" << g.nu
      << " | teeth=" << m.teeth << " across=" << m.across << " flank=" << m.flank << " fillet=" << m.fillet
      << " foot=" << m.foot << " root=" << m.root << " rim=" << m.rim << " grading=" << m.flank_grading
      << " refinement=" << m.refinement << " | samples=" << s.samples << " depth=" << s.reference_depth_mm
      << " a_ref=" << s.load_half_width_mm << " offsets=" << s.max_offset;
    return k.str();
}

std::string default_cache_dir() {
    if (const char* d = std::getenv("GEAROPT_CACHE_DIR"); d && *d) return d;
    if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/gearopt";
    if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/gearopt";
    return ".gearopt-cache";
}

FlankCompliance compute_flank_compliance(const GearGeometry& g, const GearMeshSettings& mesh_settings,
                                         const ComplianceSettings& s, const std::optional<std::string>& cache_dir) {
    const auto t0 = std::chrono::steady_clock::now();
    s.validate("compliance settings of the " + g.name);
    const std::string key = compliance_cache_key(g, mesh_settings, s);
    FlankCompliance c;
    c.gear_name = g.name;
    if (cache_dir && load_cache(cache_file(*cache_dir, key), key, c)) {
        c.gear_name = g.name;
        c.from_cache = true;
        c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return c;
    }

    const GearBody body = build_gear_body(g, mesh_settings);
    const Mesh& mesh = body.mesh;
    const int half = (body.teeth - 1) / 2;
    require(s.max_offset <= half, "compliance settings of the " + g.name, "fem.max_offset", s.max_offset,
            "the rule: at most (teeth − 1)/2 = " + std::to_string(half) + " neighbours are modelled");
    c.z = g.z;
    c.max_offset = s.max_offset;
    c.depth = s.reference_depth_mm;
    c.load_half_width = s.load_half_width_mm;
    c.dofs = mesh.dof_count();
    c.elements = mesh.element_count();

    // Sample roll angles: uniform in arc length (s = r_b ξ²/2) from a_ref above the form circle to the tip.
    const double xi_form = g.roll_angle(g.r_form), xi_tip = g.roll_angle(g.ra);
    const double xi_lo = std::sqrt(xi_form * xi_form + 2.0 * s.load_half_width_mm / g.rb);
    const int n = s.samples;
    c.roll.resize(n);
    for (int i = 0; i < n; ++i) c.roll[i] = std::sqrt(xi_lo * xi_lo + (xi_tip * xi_tip - xi_lo * xi_lo) * i / (n - 1.0));
    c.tip_corner = g.involute_point(g.ra);

    // Stiffness, bore clamped: every prescribed value is zero, so K_ff assembled directly is all that is
    // needed (no lift in reduce_load). One factorization.
    const PlaneStrainMaterial material{g.E, g.nu};
    const DofMap dofs(mesh.dof_count(), clamp_nodes(body.bore_nodes));
    const CholmodFactor factor(assemble_stiffness(mesh, material, dofs));

    // Load cases: n distributed normal loads on tooth 0's right flank, then tip-corner x and y.
    const std::vector<BoundaryEdge> boundary = boundary_edges(mesh);
    const auto on_flank = [&g](const Eigen::Vector2d& p) {
        const double R = p.norm();
        if (R < g.r_form - 1e-9 || R > g.ra + 1e-9 || p.x() <= 0) return false;
        return std::abs(polar_angle(p) - g.involute_half_angle(std::max(R, g.rb))) * R < 1e-7;
    };
    const std::vector<BoundaryEdge> flank_edges = edges_where(mesh, boundary, on_flank);
    if (flank_edges.empty()) throw NumericalError("gear mesh of the " + g.name + ": no boundary edge found on the loaded flank");
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(mesh.dof_count(), n + 2);
    std::vector<Eigen::Vector2d> points(n), normals(n);
    const double a = s.load_half_width_mm;
    for (int j = 0; j < n; ++j) {
        const double R = g.radius_at_roll(c.roll[j]);
        points[j] = g.involute_point(R);
        normals[j] = involute_normal(g, R);
        const Eigen::Vector2d p = points[j], nrm = normals[j], tan(-nrm.y(), nrm.x());
        std::vector<BoundaryEdge> near;
        for (const auto& e : flank_edges) {
            double dmin = 1e300;
            for (int q : e.nodes) dmin = std::min(dmin, (mesh.nodes.col(q) - p).norm());
            if (dmin < a + 1.5) near.push_back(e);
        }
        const TractionField hertz = [&](const Eigen::Vector2d& x, const Eigen::Vector2d&) -> Eigen::Vector2d {
            const double sx = (x - p).dot(tan) / a;
            if (std::abs(sx) >= 1) return Eigen::Vector2d::Zero();
            return -(2.0 / (kPi * a)) * std::sqrt(1 - sx * sx) * nrm;
        };
        Eigen::VectorXd f = traction_load(mesh, near, hertz, 12);
        // Normalise to a unit resultant along the inward normal (the pressure is cut at the tip corner).
        Eigen::Vector2d resultant = Eigen::Vector2d::Zero();
        for (int q = 0; q < mesh.node_count(); ++q) resultant += f.segment<2>(2 * q);
        const double along = -resultant.dot(nrm);
        if (!(along > 0.3)) throw NumericalError("flank load case " + std::to_string(j) + " of the " + g.name + " lost its load");
        F.col(j) = f / along;
    }
    F(dof_index(body.tip_corner_node, 0), n) = 1.0;
    F(dof_index(body.tip_corner_node, 1), n + 1) = 1.0;
    const Eigen::MatrixXd U = dofs.expand(factor.solve(dofs.reduce_load({}, F)));
    if (!U.allFinite()) throw NumericalError("FE solve of the " + g.name + " returned non-finite displacements");

    // Readings at the reference points of teeth −K..K.
    const PointLocator locator(mesh);
    const Eigen::Vector2d tip_normal = involute_normal(g, g.ra);
    const Eigen::Vector2d tip_ref = c.tip_corner - s.reference_depth_mm * tip_normal;
    const int offsets = 2 * c.max_offset + 1;
    c.nn.assign(offsets, Eigen::MatrixXd(n, n));
    c.flank_from_tip.assign(offsets, Eigen::MatrixXd(n, 2));
    c.tip_from_flank.assign(offsets, Eigen::MatrixXd(2, n));
    c.tip_from_tip.assign(offsets, Eigen::Matrix2d::Zero());
    for (int k = -c.max_offset; k <= c.max_offset; ++k) {
        const int ko = k + c.max_offset;
        std::vector<PointWeights> w(n);
        std::vector<Eigen::Vector2d> nk(n);
        for (int i = 0; i < n; ++i) {
            w[i] = locator.locate(to_tooth(points[i] - s.reference_depth_mm * normals[i], k, g.z));
            nk[i] = to_tooth(normals[i], k, g.z);
        }
        const PointWeights wt = locator.locate(to_tooth(tip_ref, k, g.z));
        for (int j = 0; j < n + 2; ++j) {
            const auto col = U.col(j);
            const Eigen::Vector2d ut = from_tooth(interpolate(wt, col), k, g.z);
            for (int i = 0; i < n; ++i) {
                const double approach = -interpolate(w[i], col).dot(nk[i]);
                if (j < n) c.nn[ko](i, j) = approach;
                else c.flank_from_tip[ko](i, j - n) = approach;
            }
            if (j < n) c.tip_from_flank[ko].col(j) = ut;
            else c.tip_from_tip[ko].col(j - n) = ut;
        }
    }
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (cache_dir) store_cache(cache_file(*cache_dir, key), key, c);
    return c;
}

}  // namespace gearopt::fem

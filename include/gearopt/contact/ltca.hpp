// Loaded tooth contact analysis (LTCA) of a spur gear pair over one mesh cycle: the exact evaluator
// behind every STE that gearopt reports (reference.md §2; paper §2 eqs. 6–7, §3).
//
// Two phases. Precompute (MeshModel, once per geometry and FE compliance): at each of N mesh positions
// over one base pitch, the candidate contacts — the tooth pairs on the theoretical path A–E, and outside
// it the tip corner of one gear against the mating flank (approach: gear tip on the pinion flank below
// its SAP; recess: pinion tip on the gear flank), found by a geometric search of the rigid, unrelieved
// teeth — with their contact points, normals, moment-arm ratios c_i, rigid gaps, Hertz data and the
// global compliance matrix Λ (both bodies, tooth-to-tooth coupling). Query (evaluate, thread-safe):
// the separations from the relief of both flanks, then the complementarity problem with torque balance
// at each position (contact::solve_load_sharing), giving the STE Δ on the line of action.
//
// Conventions: global frame with the pinion centre at the origin and the gear centre at (0, a_w); the
// pinion drives clockwise with the right flanks of its teeth (tooth frames as in geometry/gear.hpp).
// L = roll length along the line of action from T1 (the pinion's tangency point); pair n of a position
// sits at L_0 + n p_b, L_0 ∈ [A, A + p_b). STE Δ = r_b1 θ1 − r_b2 θ2, the relative rotation on the line
// of action, positive when the pinion lags. Units: mm, N internally; µm where names say so.
#pragma once

#include <gearopt/contact/hertz.hpp>
#include <gearopt/contact/load_sharing.hpp>
#include <gearopt/fem/flank_compliance.hpp>
#include <gearopt/geometry/gear.hpp>
#include <gearopt/geometry/relief.hpp>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace gearopt::contact {

struct ContactSettings {
    int positions = 64;               ///< mesh positions over one base pitch
    double tip_edge_radius_mm = 0.2;  ///< radius of the rounded tip edge (Hertz term of corner contacts)
    double max_rigid_gap_mm = 0.5;    ///< off-path candidates with a larger unloaded gap are not considered
    void validate(const std::string& where) const;
};

enum class ContactKind { on_path, pinion_tip, gear_tip };
const char* to_string(ContactKind k);

/// One candidate contact at one mesh position (rigid geometry; independent of the relief).
struct Candidate {
    int pair = 0;                  ///< n: pair at L_0 + n p_b
    ContactKind kind = ContactKind::on_path;
    double L = 0;                  ///< virtual position on the line of action [mm from T1]
    double xi1 = 0, xi2 = 0;       ///< roll angles of the contact point on pinion and gear flanks
    double rigid_gap = 0;          ///< unloaded, unrelieved separation along the contact normal [mm]
    double c = 1;                  ///< moment-arm ratio h1 / r_b1
    double tip_relief_factor = 1;  ///< gap increase per unit tip relief of the corner (corner contacts)
    Eigen::Vector2d d1{0, 0}, d2{0, 0};  ///< force directions on the pinion / gear (tooth frames), tip contacts
    Eigen::Vector2d point{0, 0};   ///< contact point, global frame [mm]
    HertzContact hertz;
};

struct MeshPosition {
    double L0 = 0;                     ///< position of pair 0 on the line of action [mm from T1]
    std::vector<Candidate> candidates;
    Eigen::MatrixXd compliance;        ///< Λ [mm/N], symmetric
};

/// Per-position result of an evaluation.
struct PositionResult {
    double ste_um = 0;
    std::vector<double> loads_N;       ///< per candidate
    LoadSharingStatus status = LoadSharingStatus::not_computed;
    double torque_residual = 0, max_penetration_um = 0;
    int iterations = 0;
};

/// One STE evaluation over a mesh cycle.
struct SteEvaluation {
    std::vector<PositionResult> positions;
    Eigen::VectorXd ste_mm;            ///< N values
    double total_load_N = 0;           ///< W = T1 / r_b1
    int failed_positions = 0;          ///< positions whose load sharing did not converge
    bool ok() const { return failed_positions == 0; }
};

class MeshModel {
public:
    /// Precomputes every mesh position. The compliances must be those of `geometry`'s pinion and gear.
    MeshModel(const PairGeometry& geometry, fem::FlankCompliance pinion, fem::FlankCompliance gear,
              const ContactSettings& settings);

    /// STE over one mesh cycle for `relief` at pinion torque `torque_Nmm` (≥ 0). Thread-safe.
    SteEvaluation evaluate(const ReliefDesign& relief, double torque_Nmm) const;

    const std::vector<MeshPosition>& positions() const { return positions_; }
    const PairGeometry& geometry() const { return geometry_; }
    const fem::FlankCompliance& pinion_compliance() const { return c1_; }
    const fem::FlankCompliance& gear_compliance() const { return c2_; }
    /// Pinion roll angle of pair 0 at position i [rad].
    double pinion_roll(int i) const { return positions_[i].L0 / geometry_.pinion.rb; }
    /// Unloaded gap of candidate `c` under `relief` [mm].
    double separation(const Candidate& c, const ReliefDesign& relief) const;

private:
    PairGeometry geometry_;
    fem::FlankCompliance c1_, c2_;
    ContactSettings settings_;
    std::vector<MeshPosition> positions_;
};

/// Everything the exact evaluator depends on besides the geometry.
struct EvaluatorSettings {
    fem::GearMeshSettings mesh;          ///< both gears
    fem::ComplianceSettings compliance;  ///< both gears
    ContactSettings contact;
    bool use_cache = true;
    std::string cache_dir = fem::default_cache_dir();
};

struct MeshModelBuild {
    std::shared_ptr<const MeshModel> model;
    double compliance_seconds = 0;   ///< wall time of both compliances (computed in parallel or loaded)
    bool compliance_cached = false;  ///< both loaded from the cache
};

/// Computes (or loads) both gears' compliance — one thread each — and precomputes the mesh model.
MeshModelBuild build_mesh_model(const PairGeometry& geometry, const EvaluatorSettings& settings);

}  // namespace gearopt::contact

#include <gearopt/contact/ste_analysis.hpp>

namespace gearopt::contact {

/// What a run reports about one STE evaluation (computed from the curve and the contact loads).
struct SteSummary {
    double peak_to_peak_um = 0, mean_um = 0;
    std::vector<Harmonic> harmonics_um;      ///< first K harmonics of the mesh frequency
    double harmonic_objective_um = 0;        ///< mean of the first seven amplitudes
    MeshStiffness stiffness;                 ///< k = W/Δ and its Fourier series
    double omega_n_rad_s = 0;                ///< sqrt(k0/m_e)
    double equivalent_mass_kg = 0;
    int max_pairs_in_contact = 0, min_pairs_in_contact = 0;
    double approach_extension_mm = 0;        ///< loaded contact before A along the line of action
    double recess_extension_mm = 0;          ///< loaded contact beyond E
    double max_load_share = 0, min_load_share = 1;  ///< largest / smallest share of W carried by a loaded pair
    double max_torque_residual = 0, max_penetration_um = 0;
    bool contact_loss = false;               ///< some position carries no load (zero torque) or fails
};

/// Compliance of one tooth pair at the operating pitch point [mm/N]: both bodies' FE part on the diagonal
/// at C plus the Hertz approach per unit load at the load `load_N` (the reference-depth check of
/// reference.md §2).
double pitch_point_pair_compliance(const PairGeometry& g, const fem::FlankCompliance& pinion,
                                   const fem::FlankCompliance& gear, double load_N);

/// Summary of `e` (an evaluation of `model`); `harmonic_count` harmonics (≤ (N−1)/2).
SteSummary summarize(const MeshModel& model, const SteEvaluation& e, int harmonic_count = 10);

}  // namespace gearopt::contact

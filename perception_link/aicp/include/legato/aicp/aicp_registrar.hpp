#pragma once
// Auto-tuned ICP (paper §V-C, [16]): each reading is aligned to a common reference cloud, from
// the estimator's pose, with the outlier filter tuned by the overlap; the alignment is accepted
// by the success tests of eq. 7-9 and an alignability check; when the overlap falls below 11 %
// (or, with reference_update_on_refusal, when eq. 7-9 refuse a reading) the reference is replaced
// by the latest successfully aligned cloud. Beyond the paper, replaced references are kept as
// keyframes (AicpParams::kept_references): a cloud aligned far from every reference becomes one,
// and a reading is aligned to the kept one nearest it.
#include <cstdint>
#include <memory>
#include <vector>

#include "legato/aicp/aicp_params.hpp"
#include "legato/aicp/lidar_geometry.hpp"
#include "legato/aicp/point_cloud.hpp"
#include "legato/aicp/point_to_plane_icp.hpp"

namespace legato::aicp {

enum class AicpOutcome : std::uint8_t {
  kAligned = 0,      // success: the corrected pose is a measurement for the estimator
  kReferenceSet,     // the first cloud (or one after a reset) became the reference
  kTooFewPoints,     // the cloud is empty or tiny after filtering
  kResidualTooHigh,  // eq. 7, 8 or 9 failed: probably a wrong alignment
  kDegenerate,       // the matched normals leave a direction unconstrained (a corridor)
  kNoMatches,        // too few reading points near the reference (a wrong initial guess)
  kReferenceReset,   // overlap below the threshold and no aligned cloud to take: this cloud
                     // becomes the reference, unaligned
  kInvalidInput,     // the reading's pose is not finite
};
const char* outcome_name(AicpOutcome o);

struct AicpResult {
  AicpOutcome outcome = AicpOutcome::kTooFewPoints;
  std::int64_t capture_ns = 0;
  double overlap = 0.0;          // Omega of the reading against the reference it was aligned to
  double residual_mean_m = 0.0;  // eq. 7, kept matches
  double residual_q50_m = 0.0;   // eq. 8, kept matches
  double residual_q_overlap_m = 0.0;  // eq. 9: all matches, at clamp(Omega, 0.25, 0.70)
  double keep_ratio = 0.0;
  int iterations = 0;
  int points = 0;  // in the filtered reading
  int kept = 0;
  double matched_fraction = 0.0;  // reading points with a reference point within max_correspondence
  double constraint_translation = 0.0;  // the weakest direction's share (alignability)
  double constraint_rotation = 0.0;
  /// kAligned: the translation directions (world, the first weak_directions columns of
  /// weak_axes) that the scene barely fixed, a partial alignment (AicpParams::
  /// partial_alignment): the covariance there is weak_direction_sigma_m. 0 for a full one.
  int weak_directions = 0;
  Mat3 weak_axes = Mat3::Identity();
  bool reference_updated = false;   // the reference was replaced before this alignment
  bool reference_returned = false;  // ... by the kept one nearest the reading (return_overlap)
  bool became_keyframe = false;     // kAligned: this cloud is the reference from now on
  std::uint32_t reference_id = 0;
  /// kAligned in full: this cloud's id, the reference_id of later readings if it becomes the
  /// reference (a forced update or a keyframe).
  std::uint32_t cloud_id = 0;
  int reference_generation = 0;  // updates between the reference and the first one
  /// kAligned: the base pose at capture_ns in the world, its covariance ([position, rotation
  /// vector as a base-frame perturbation]), and the correction applied to the estimator's pose.
  Mat3 R_w_b = Mat3::Identity();
  Vec3 p_w_b = Vec3::Zero();
  Matrix6 covariance = Matrix6::Identity();
  Mat3 R_correction = Mat3::Identity();
  Vec3 t_correction = Vec3::Zero();
};

class AicpRegistrar {
 public:
  AicpRegistrar(const LidarGeometry& geometry, const AicpParams& params);
  ~AicpRegistrar();
  AicpRegistrar(const AicpRegistrar&) = delete;
  AicpRegistrar& operator=(const AicpRegistrar&) = delete;

  AicpResult process(const Reading& reading);
  [[nodiscard]] bool has_reference() const;

 private:
  struct Reference;  // a filtered cloud with normals, its sensor's base pose, occupancy and tree
  struct Candidate;  // an aligned reading: the reference after the next forced update
  std::unique_ptr<Reference> make_reference(std::uint32_t id, const Mat3& R_w_b, const Vec3& p_w_b,
                                            const Points& points) const;
  /// The latest aligned cloud as the reference; false (reference kept) if there is none.
  bool promote_last_aligned();
  /// `next` becomes the reference; the one it replaces is kept (AicpParams::kept_references;
  /// when full, the one farthest from `next` goes).
  void replace_reference(std::unique_ptr<Reference> next);
  /// The kept reference nearest the reading's sensor becomes the reference, if it is nearer than
  /// the current one by more than return_hysteresis_m and overlaps the reading (its points) by
  /// return_overlap or more.
  bool return_to_kept(const Points& points, const Vec3& reading_sensor);
  /// Whether `sensor` is at least keyframe_spacing_m from every reference's sensor.
  [[nodiscard]] bool far_from_every_reference(const Vec3& sensor) const;
  [[nodiscard]] Vec3 sensor_of(const Reference& r) const;
  /// ICP of the reading against the reference and the tests of eq. 7-9 and alignability, and a
  /// partial alignment when only translation is weak (AicpParams::partial_alignment); fills res's
  /// figures and returns its outcome (kAligned or why not).
  AicpOutcome align(const PointsWithNormals& points, const Reading& reading, AicpResult& res,
                    IcpResult& icp) const;
  /// One ICP with the frozen translation directions left alone, and its tests.
  AicpOutcome align_once(const PointsWithNormals& points, const Weak& frozen, AicpResult& res,
                         IcpResult& icp) const;

  LidarGeometry geometry_;
  AicpParams params_;
  std::unique_ptr<Reference> reference_;
  std::vector<std::unique_ptr<Reference>> kept_;  // replaced references, oldest first
  std::unique_ptr<Candidate> last_aligned_;       // the latest successfully aligned reading
  std::uint32_t next_id_ = 1;
};

}  // namespace legato::aicp

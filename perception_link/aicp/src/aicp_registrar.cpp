#include "legato/aicp/aicp_registrar.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

#include "legato/aicp/cloud_filters.hpp"
#include "legato/aicp/overlap.hpp"

namespace legato::aicp {

const char* outcome_name(AicpOutcome o) {
  switch (o) {
    case AicpOutcome::kAligned:
      return "aligned";
    case AicpOutcome::kReferenceSet:
      return "reference_set";
    case AicpOutcome::kTooFewPoints:
      return "too_few_points";
    case AicpOutcome::kResidualTooHigh:
      return "residual_too_high";
    case AicpOutcome::kDegenerate:
      return "degenerate";
    case AicpOutcome::kNoMatches:
      return "no_matches";
    case AicpOutcome::kReferenceReset:
      return "reference_reset";
    case AicpOutcome::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

struct AicpRegistrar::Reference {
  std::uint32_t id = 0;
  Mat3 R_w_b = Mat3::Identity();  // the base pose of its sensor (for the field of view)
  Vec3 p_w_b = Vec3::Zero();
  MatchTarget target;
  OccupancyGrid grid;
  int generation = 0;  // updates between it and the first reference
  /// The ICP matches `surfaces`; the overlap counts the cells of the points as `measured`.
  Reference(std::uint32_t i, const Mat3& R, const Vec3& p, PointsWithNormals::Ptr surfaces,
            const PointsWithNormals& measured, double cell)
      : id(i), R_w_b(R), p_w_b(p), target(std::move(surfaces)), grid(measured, cell) {}
};

struct AicpRegistrar::Candidate {
  std::uint32_t id = 0;
  int generation = 0;             // its reference's, plus one
  Mat3 R_w_b = Mat3::Identity();  // its corrected base pose
  Vec3 p_w_b = Vec3::Zero();
  Points::Ptr points;  // filtered, aligned, in the world frame
};

AicpRegistrar::AicpRegistrar(const LidarGeometry& geometry, const AicpParams& params)
    : geometry_(geometry), params_(params) {}

AicpRegistrar::~AicpRegistrar() = default;

bool AicpRegistrar::has_reference() const { return reference_ != nullptr; }

std::unique_ptr<AicpRegistrar::Reference> AicpRegistrar::make_reference(
    std::uint32_t id, const Mat3& R_w_b, const Vec3& p_w_b, const Points& points) const {
  // Normals, the kd-tree and the occupancy are built once per reference, not per reading: a
  // reading is matched by its points alone.
  const Vec3 viewpoint = geometry_.sensor_in_world(R_w_b, p_w_b);
  const PointsWithNormals::Ptr measured =
      with_normals(points, params_.normal_neighbours, viewpoint);
  if (static_cast<int>(measured->size()) < params_.min_points) return nullptr;
  // The ICP matches the reference's surfaces (AicpParams::reference_plane_max_variation): each
  // reading point's residual (eq. 7-9) is then its own range noise, not its and a reference
  // point's. The overlap's cells keep the points as measured: a flat floor on a cell boundary,
  // its points pulled onto one side of it, would otherwise leave the reading's points on the
  // other side uncounted (in the storage yard, 13 m on, Omega 0.19 where it is 0.22).
  PointsWithNormals::Ptr surfaces(new PointsWithNormals(*measured));
  if (params_.reference_plane_max_variation > 0.0)
    project_onto_local_planes(*surfaces, params_.normal_neighbours,
                              params_.reference_plane_max_variation);
  return std::make_unique<Reference>(id, R_w_b, p_w_b, surfaces, *measured, params_.overlap_cell_m);
}

namespace {

/// The share of the weakest eigen-direction in a symmetric 3 x 3 information block.
double weakest_share(const Mat3& block) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(block);
  const double trace = block.trace();
  return trace > 0.0 ? std::max(0.0, es.eigenvalues()(0)) / trace : 0.0;
}

/// Covariance of [w, d] about the kept points' centroid c: variance times the inverse
/// information. With frozen translation directions (a partial alignment), about the base b: the
/// inverse over the other directions, and weak_direction_sigma_m along the frozen ones.
Matrix6 alignment_covariance(const Matrix6& information, double variance, const Weak& frozen,
                             const Vec3& c, const Vec3& b, const AicpParams& params) {
  if (frozen.count == 0) return variance * information.inverse();
  using Reduced = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  // [w, d_c] = A [w, d_b]: a point p moves by w x (p - c) + d_c = w x (p - b) + d_b.
  Matrix6 A = Matrix6::Identity();
  A.bottomLeftCorner<3, 3>() = skew(b - c);
  const FreeBasis B = free_basis(frozen);
  const FreeBasis AB = A * B;
  const Reduced reduced = AB.transpose() * information * AB;
  Matrix6 cov_b = variance * B * reduced.inverse() * B.transpose();
  const double s2 = params.weak_direction_sigma_m * params.weak_direction_sigma_m;
  for (int i = 0; i < frozen.count; ++i)
    cov_b.bottomRightCorner<3, 3>() += s2 * frozen.axes.col(i) * frozen.axes.col(i).transpose();
  return A * cov_b * A.transpose();
}

}  // namespace

bool AicpRegistrar::promote_last_aligned() {
  if (!last_aligned_) return false;
  std::unique_ptr<Reference> promoted = make_reference(
      last_aligned_->id, last_aligned_->R_w_b, last_aligned_->p_w_b, *last_aligned_->points);
  const int generation = last_aligned_->generation;
  last_aligned_.reset();
  if (!promoted) return false;
  promoted->generation = generation;
  replace_reference(std::move(promoted));
  return true;
}

Vec3 AicpRegistrar::sensor_of(const Reference& r) const {
  return geometry_.sensor_in_world(r.R_w_b, r.p_w_b);
}

void AicpRegistrar::replace_reference(std::unique_ptr<Reference> next) {
  if (reference_ && params_.kept_references > 0) {
    if (kept_.size() >= static_cast<std::size_t>(params_.kept_references)) {
      // The one farthest from the new reference goes (the first of them: the oldest).
      const Vec3 here = sensor_of(*next);
      const auto far =
          std::max_element(kept_.begin(), kept_.end(), [&](const auto& a, const auto& b) {
            return (sensor_of(*a) - here).norm() < (sensor_of(*b) - here).norm();
          });
      kept_.erase(far);
    }
    kept_.push_back(std::move(reference_));
  }
  reference_ = std::move(next);
}

bool AicpRegistrar::return_to_kept(const Points& points, const Vec3& reading_sensor) {
  // The kept reference nearest the reading, if it is nearer than the current one by more than
  // the hysteresis and overlaps the reading by return_overlap or more.
  double nearest = (sensor_of(*reference_) - reading_sensor).norm() - params_.return_hysteresis_m;
  auto best = kept_.end();
  for (auto k = kept_.begin(); k != kept_.end(); ++k) {
    const Reference& r = **k;
    const double d = (sensor_of(r) - reading_sensor).norm();
    if (d >= nearest) continue;
    if (overlap(points, reading_sensor, r.grid, r.R_w_b, r.p_w_b, geometry_, params_) <
        params_.return_overlap)
      continue;
    nearest = d;
    best = k;
  }
  if (best == kept_.end()) return false;
  std::unique_ptr<Reference> back = std::move(*best);
  kept_.erase(best);
  replace_reference(std::move(back));
  return true;
}

bool AicpRegistrar::far_from_every_reference(const Vec3& sensor) const {
  if ((sensor_of(*reference_) - sensor).norm() < params_.keyframe_spacing_m) return false;
  for (const auto& r : kept_)
    if ((sensor_of(*r) - sensor).norm() < params_.keyframe_spacing_m) return false;
  return true;
}

AicpOutcome AicpRegistrar::align_once(const PointsWithNormals& points, const Weak& frozen,
                                      AicpResult& res, IcpResult& icp) const {
  icp = point_to_plane_icp(points, reference_->target, res.keep_ratio, params_, frozen);
  res.iterations += icp.iterations;
  res.kept = icp.kept;
  res.matched_fraction = static_cast<double>(icp.matches) / static_cast<double>(points.size());
  if (icp.kept < 6 || icp.matches < params_.min_points / 4) {
    return AicpOutcome::kNoMatches;
  }
  // Success tests, eq. 7-9.
  double sum = 0.0;
  for (double r : icp.kept_residuals) sum += r;
  res.residual_mean_m = sum / static_cast<double>(icp.kept_residuals.size());
  res.residual_q50_m = quantile(icp.kept_residuals, 0.5);
  // Eq. 9's quantile at the overlap as the outlier filter uses it, clamp(Omega, trim_min,
  // trim_max): at an overlap near 1 the plain Omega-quantile is the largest residual of all,
  // which any real cloud (a moved chair, a person) fails.
  res.residual_q_overlap_m = quantile(icp.all_residuals, res.keep_ratio);
  res.R_correction = icp.R;
  res.t_correction = icp.t;
  // Alignability: the weakest direction of the matched normals' information.
  const Matrix6 H = icp.information / static_cast<double>(icp.kept);
  res.constraint_translation = weakest_share(H.bottomRightCorner<3, 3>());
  res.constraint_rotation = weakest_share(H.topLeftCorner<3, 3>());
  if (!(res.residual_mean_m < params_.alpha_m && res.residual_q50_m < params_.alpha_m &&
        res.residual_q_overlap_m < params_.alpha_m)) {
    return AicpOutcome::kResidualTooHigh;
  }
  if (res.constraint_rotation < params_.min_constraint) return AicpOutcome::kDegenerate;
  if (frozen.count == 0 && res.constraint_translation < params_.min_constraint)
    return AicpOutcome::kDegenerate;
  return AicpOutcome::kAligned;
}

AicpOutcome AicpRegistrar::align(const PointsWithNormals& points, const Reading& reading,
                                 AicpResult& res, IcpResult& icp) const {
  res.reference_id = reference_->id;
  res.reference_generation = reference_->generation;
  res.keep_ratio = std::clamp(res.overlap, params_.trim_min, params_.trim_max);
  res.iterations = 0;
  res.weak_directions = 0;
  const AicpOutcome full = align_once(points, Weak{}, res, icp);
  const bool weak_translation_only = res.constraint_translation < params_.min_constraint &&
                                     res.constraint_rotation >= params_.min_constraint;
  if (!params_.partial_alignment || !weak_translation_only ||
      (full != AicpOutcome::kDegenerate && full != AicpOutcome::kResidualTooHigh)) {
    return full;
  }
  // Partial alignment: ICP once more from the estimator's pose, with the weak translation
  // directions of the first solution left alone. It has less evidence than a full alignment, so
  // it is accepted only as a small correction that the full one agrees with across the weak
  // directions (AicpParams::partial_max_*).
  Weak frozen = weak_translation(icp.information.bottomRightCorner<3, 3>(), params_.min_constraint);
  frozen.pivot = reading.p_w_b;
  // The base after the full alignment, which slid along the weak directions.
  const Vec3 base_full = icp.R * reading.p_w_b + icp.t;
  const Mat3 R_full = icp.R;
  const AicpOutcome partial = align_once(points, frozen, res, icp);
  if (partial != AicpOutcome::kAligned) return partial;
  const Vec3 base = icp.R * reading.p_w_b + icp.t;
  // Where the full alignment put the base: along the weak directions it slid there, weak
  // evidence that the covariance (weak_direction_sigma_m) weighs as such; across them and in
  // attitude it must agree with this one (in a corridor it slides along the axis only; a wrong
  // guess that a floor makes look aligned does not).
  const Vec3 full_minus_partial = base_full - base;
  Vec3 slide = Vec3::Zero();
  for (int i = 0; i < frozen.count; ++i)
    slide += full_minus_partial.dot(frozen.axes.col(i)) * frozen.axes.col(i);
  const Vec3 apart = full_minus_partial - slide;
  const double moved_m = (base + slide - reading.p_w_b).norm();
  const double turned_rad = Eigen::AngleAxisd(icp.R).angle();
  const double apart_rad = Eigen::AngleAxisd(R_full * icp.R.transpose()).angle();
  if (moved_m > params_.partial_max_correction_m ||
      turned_rad > params_.partial_max_correction_rad ||
      apart.norm() > params_.partial_max_disagreement_m ||
      apart_rad > params_.partial_max_disagreement_rad) {
    return AicpOutcome::kDegenerate;
  }
  icp.t += slide;
  icp.centroid += slide;  // the kept points, moved with the reading (the covariance's pivot)
  res.t_correction = icp.t;
  res.weak_directions = frozen.count;
  res.weak_axes = frozen.axes;
  return AicpOutcome::kAligned;
}

AicpResult AicpRegistrar::process(const Reading& reading) {
  AicpResult res;
  res.capture_ns = reading.end_ns;
  if (!reading.R_w_b.allFinite() || !reading.p_w_b.allFinite() || !reading.points) {
    res.outcome = AicpOutcome::kInvalidInput;
    return res;
  }
  const Points::Ptr voxels = voxel_filter(*reading.points, params_.voxel_leaf_m);
  res.points = static_cast<int>(voxels->size());
  if (res.points < params_.min_points) return res;  // kTooFewPoints
  // This reading as the reference (the first, or after a reset).
  auto become_reference = [&](AicpOutcome outcome) {
    std::unique_ptr<Reference> ref =
        make_reference(next_id_, reading.R_w_b, reading.p_w_b, *voxels);
    if (!ref) return res;  // too few points with a normal: kTooFewPoints
    ++next_id_;
    // A reset's cloud is placed with the estimator's pose: one more step from the first.
    ref->generation = reference_ ? reference_->generation + 1 : 0;
    replace_reference(std::move(ref));
    last_aligned_.reset();
    res.outcome = outcome;
    res.reference_id = reference_->id;
    res.reference_generation = reference_->generation;
    return res;
  };
  if (!reference_) return become_reference(AicpOutcome::kReferenceSet);
  Points::Ptr subset = voxels;
  if (params_.max_reading_points > 0 && res.points > params_.max_reading_points) {
    const std::size_t stride =
        (voxels->size() + static_cast<std::size_t>(params_.max_reading_points) - 1) /
        static_cast<std::size_t>(params_.max_reading_points);
    subset.reset(new Points);
    subset->reserve(voxels->size() / stride + 1);
    for (std::size_t i = 0; i < voxels->size(); i += stride) subset->push_back((*voxels)[i]);
  }
  const Points& points = *subset;
  const Vec3 reading_sensor = geometry_.sensor_in_world(reading.R_w_b, reading.p_w_b);
  auto omega = [&] {
    return overlap(points, reading_sensor, reference_->grid, reference_->R_w_b, reference_->p_w_b,
                   geometry_, params_);
  };
  if (return_to_kept(points, reading_sensor)) {
    res.reference_updated = res.reference_returned = true;
  }
  res.overlap = omega();
  if (res.overlap < params_.reference_update_overlap) {
    // Forced reference update: the latest successfully aligned cloud (paper §V-C).
    if (!promote_last_aligned()) return become_reference(AicpOutcome::kReferenceReset);
    res.reference_updated = true;
    res.overlap = omega();
  }
  // The reading's normals, turned toward its sensor at the sweep's end, for the ICP's normal
  // check (AicpParams::min_normal_cos).
  const PointsWithNormals::Ptr with_normal =
      with_normals(points, params_.normal_neighbours, reading_sensor);
  IcpResult icp;
  AicpOutcome outcome = align(*with_normal, reading, res, icp);
  if (outcome == AicpOutcome::kResidualTooHigh && params_.reference_update_on_refusal &&
      promote_last_aligned()) {
    res.reference_updated = true;
    res.overlap = omega();
    outcome = align(*with_normal, reading, res, icp);
  }
  if (outcome != AicpOutcome::kAligned) {
    res.outcome = outcome;
    return res;
  }
  // The corrected base pose and its covariance.
  res.R_w_b = icp.R * reading.R_w_b;
  res.p_w_b = icp.R * reading.p_w_b + icp.t;
  double ss = 0.0;
  for (double r : icp.kept_residuals) ss += r * r;
  const double variance = ss / std::max(1.0, static_cast<double>(icp.kept - 6));
  const Matrix6 cov_x = alignment_covariance(
      icp.information, params_.covariance_inflation * variance,
      Weak{res.weak_directions, res.weak_axes}, icp.centroid, res.p_w_b, params_);
  // [w, d] about the centroid c -> [base position (world), rotation vector (base frame)]:
  // dp = w x (p - c) + d, dtheta = R^T w.
  Matrix6 G = Matrix6::Zero();
  G.topLeftCorner<3, 3>() = -skew(res.p_w_b - icp.centroid);
  G.topRightCorner<3, 3>() = Mat3::Identity();
  G.bottomLeftCorner<3, 3>() = res.R_w_b.transpose();
  res.covariance = G * cov_x * G.transpose();
  res.covariance = 0.5 * (res.covariance + res.covariance.transpose());
  for (int i = 0; i < 3; ++i) {
    res.covariance(i, i) += params_.min_sigma_position_m * params_.min_sigma_position_m;
    res.covariance(i + 3, i + 3) += params_.min_sigma_rotation_rad * params_.min_sigma_rotation_rad;
  }
  res.outcome = AicpOutcome::kAligned;
  // This cloud, aligned, is the candidate for the next forced reference update; one aligned in
  // part is not: along its weak directions it carries the estimator's drift.
  if (res.weak_directions > 0) return res;
  auto candidate = std::make_unique<Candidate>();
  candidate->id = next_id_++;
  candidate->generation = reference_->generation + 1;
  res.cloud_id = candidate->id;
  candidate->R_w_b = res.R_w_b;
  candidate->p_w_b = res.p_w_b;
  candidate->points.reset(new Points(*voxels));
  for (auto& p : candidate->points->points) {
    const Vec3 q = icp.R * p.getVector3fMap().cast<double>() + icp.t;
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
  }
  last_aligned_ = std::move(candidate);
  // A keyframe: this cloud becomes the reference now if it was taken farther than the spacing
  // from every reference (kept or current), so that the next readings are aligned to a near one.
  if (params_.kept_references > 0 && params_.keyframe_spacing_m > 0.0 &&
      far_from_every_reference(geometry_.sensor_in_world(res.R_w_b, res.p_w_b)))
    res.became_keyframe = promote_last_aligned();
  return res;
}

}  // namespace legato::aicp

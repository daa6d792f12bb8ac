#pragma once
// AICP's tuning (docs/aicp.md): the pre-filters, the ICP, the overlap-tuned outlier filter, the
// success tests of paper eq. 7-9 and the forced reference update.
namespace legato::aicp {

struct AicpParams {
  // Pre-filters.
  double min_range_m = 0.5;  // range window of each beam
  double max_range_m = 15.0;
  double voxel_leaf_m = 0.08;  // voxel grid
  int normal_neighbours = 12;  // points in each normal's plane fit
  // The reference's points on flat ground and faces moved onto the plane through their
  // normal_neighbours (project_onto_local_planes): those whose surface variation is at most this
  // (aicp_cloud_filters_test: ground with 1 cm noise at 0.3 m spacing 0.0004 median, 0.0012 at
  // most; within 3 cm of a corner's edge 0.089 median, 0.019 at least). 0: off.
  // A sweep far from the reference shares with it only points that both saw from far, one per
  // voxel, each a range sigma off its surface: against the reference's noisy points the residual
  // of eq. 7 carries both clouds' noise and reaches alpha (1 cm) on its own. In the ramped yard of
  // test_aicp_sim_arena.cpp, six sweeps at Omega 0.12-0.16: residual mean 10.0-10.8 mm without
  // it (five refused), 8.3-9.7 mm with it (all aligned, to 16 mm).
  double reference_plane_max_variation = 0.01;
  int min_points = 300;  // a cloud with fewer after filtering is refused
  // A reading with more points after the voxel grid is matched by an even subset of them (every
  // k-th point): the ICP's cost is its nearest-neighbour searches. The reference keeps them all.
  int max_reading_points = 12000;
  // ICP (point-to-plane).
  double max_correspondence_m = 0.5;  // matches farther apart are never used
  // The outlier filter keeps compatible matches first: the reading's normal at its point and the
  // reference's, each turned toward its own sensor, with a cosine of at least this (0.3: within
  // 73 deg). A point on a face the reference never saw (the far side of a crate, a face round
  // the corner) otherwise matches the near side's plane and pulls the reading toward the
  // reference: in the storage yard of test_aicp_sim_arena.cpp, 15 and 27 mm at 10 and 12 m from
  // the reference, against 4 and 12 mm with it. At 0.7 the yard does better still, but a
  // cluttered room loses too many good matches at edges (test_icp.cpp). -1 turns it off.
  double min_normal_cos = 0.3;
  int max_iterations = 60;
  double converged_translation_m = 1e-4;  // an update smaller than both ends the iterations
  double converged_rotation_rad = 1e-5;
  // The outlier filter: the matches kept are the closest fraction clamp(Omega, min, max). AICP
  // [16] floors it at 0.25; our Omega is the measured share of the reading that the reference
  // saw (within 0.05 of the truth, test_aicp_sim_arena.cpp), so the floor is the forced update's
  // 11 %, below which no reading is aligned. At Omega 0.11-0.16 a floor of 0.25 keeps about as
  // many outliers as inliers: in the ramped yard, 11-13 m from the reference, ICP then ends with
  // residual means of 40-130 mm (refused), where with keep = Omega the sweeps align.
  double trim_min = 0.11;
  double trim_max = 0.70;
  // Success (eq. 7-9): mean and median residual of the kept matches, and the quantile of all
  // matches at the outlier filter's ratio clamp(Omega, trim_min, trim_max), below alpha.
  double alpha_m = 0.01;
  // Alignability: the weakest direction of the matched normals must carry at least this share
  // of the constraint (translation; rotation scaled by the cloud's radius). A corridor has ~0
  // along its axis.
  double min_constraint = 0.03;
  // Partial alignment: a reading whose translation is fixed in one or two directions only (a
  // corridor, a long hall) is aligned in the others by an ICP that does not move it along the
  // weak ones. Along them the AICP pose takes where the full ICP slid to, weak evidence, with
  // this standard deviation. False: such a reading is refused (kDegenerate). A weak rotation is
  // always refused.
  bool partial_alignment = true;
  double weak_direction_sigma_m = 0.25;
  // A partial alignment has less evidence than a full one. It is accepted only if it moves the
  // estimator's base position and attitude by no more than the first two, and if the full
  // alignment (which slid along the weak directions) put the base within the last two of it
  // across them and in attitude: in a corridor the two agree to millimetres; a wrong guess that
  // the floor alone makes pass eq. 7-9 does not (test_icp.cpp: 10 cm, 1.8 deg). Else kDegenerate.
  double partial_max_correction_m = 0.5;
  double partial_max_correction_rad = 0.05;  // 2.9 deg
  double partial_max_disagreement_m = 0.02;
  double partial_max_disagreement_rad = 0.0044;  // 0.25 deg
  // Overlap (Omega): reading points inside the reference's field of view and range that fall in
  // a cell of this size occupied by the reference.
  double overlap_cell_m = 0.4;
  // ... and only where a reference surface in that cell faces the reading's sensor (overlap.hpp).
  bool overlap_facing_sensor = true;
  // Below this overlap the reference is replaced by the latest successfully aligned cloud.
  double reference_update_overlap = 0.11;
  // A reading refused by eq. 7-9 against the reference is aligned once more against the latest
  // successfully aligned cloud, which becomes the reference (it is nearer the reading). Far from
  // the reference its walls are seen from 6-9 m and the residuals grow past alpha while the
  // overlap is still far above 11 %: without this, every sweep there is refused and the
  // estimator drifts until the overlap rule fires.
  bool reference_update_on_refusal = true;
  // A map of keyframes: references replaced by an update are kept (at most this many; 0: the
  // paper's single reference, replaced by the forced update only). Each reading is aligned to the
  // kept reference nearest it if that one is nearer than the current by return_hysteresis_m and
  // overlaps it by return_overlap or more; an aligned cloud taken keyframe_spacing_m or more from
  // every reference becomes one at once. Walking back over ground already mapped, the readings
  // are aligned to the references taken there before, and the chain of updates (each one adds
  // its ICP's error) grows with the distance from the first, not with the time walked.
  int kept_references = 8;
  double return_overlap = 0.5;
  double return_hysteresis_m = 1.0;
  double keyframe_spacing_m = 4.0;
  // Place a sweep's lines with the odometry position (the published velocity integrated,
  // OdometryTrack) and move the cloud into the world by the published pose at its end: a
  // correction applied during the sweep (a VO window, an AICP pose) makes the published position
  // jump, and lines placed across the jump no longer make one rigid cloud. False: the published
  // positions themselves.
  bool place_with_odometry = true;
  // Covariance of an alignment: the ICP's (residual variance times the inverse information),
  // times this, and no smaller than the floors.
  double covariance_inflation = 10.0;
  double min_sigma_position_m = 0.01;
  double min_sigma_rotation_rad = 0.002;
};

}  // namespace legato::aicp

// "bricpsf-movable": BRICPSF for movable objects (METHOD.md §7, thesis §5.5). No shared cumulative
// cloud and no free space: each hypothesis carries its own map PC^k_cum,t (world frame). Per valid step:
//   motion estimate: ICP of PC_new,t onto the object at T_k gives dT (limited, see movable_motion.hpp);
//   T_k <- dT T_k; map <- voxel_grid_filter(dT map ∪ PC_new,t, voxel_leaf);
//   Eq 5.5 weight: penalty_pts * penalty_icp * wt_cont(map vs object at the new pose);
//   new hypotheses: Batch RANSAC on PC_new,t (N = num_triplets_movable, penalty_icp = 1, map = PC_new,t
//   voxel-filtered); the state keeps the best round(Psi np) evolved and np - round(Psi np) new.
// Eq 5.6's pts_min / pts_max are taken over every hypothesis weighed this step (the evolved state and
// the np best new ones), so the weights that decide the resampling are the weights reported.
// **Decision** (Eq 5.6's pts): the number of measured points that contributed to the creation and
// evolution of the hypothesis (thesis §5.5.2: "the number of points that have contributed"), i.e. the
// sum of |PC_new| over the valid steps since its origin step — not the voxel count of its map. The
// voxel count rewards a wrong motion estimate: a map whose merges do not line up spreads over more
// voxels than the consistent map of the true hypothesis (measured on the movable sessions: the true
// hypothesis, born with wrong ones in the same Batch RANSAC, lost its rank through penalty_pts alone).
// Hypotheses born at the same step now share pts, so wt_cont decides between them; older hypotheses
// still rank above newer ones of equal fit, as Eq 5.6 intends.
// **Decision** (Eq 5.5's wt_cont scale): wt_cont (Eq 5.2 with the Eq 4.1 errors) is computed with
// d_outlier_movable (default 1 cm), not the static methods' d_outlier (0.20 m as printed in §6.1.3).
// Eq 5.5 multiplies wt_cont by penalties of 0.8-1.0 (Eq 5.6) and 0.9 (penalty_icp), so its ranking
// depends on wt_cont's scale, where a static ranking by wt_cont alone does not. At 0.20 m a map
// 2 mm off the surface gives wt_cont = 0.9999 and one 8 mm off 0.998: the penalties decided alone
// and the oldest hypothesis led whatever its fit (measured on the 12 movable sessions: top-1 always
// the oldest, 2 of 12 correct; docs/accuracy.md "Session 5: movable"). At 1 cm the same maps give
// 0.96 and 0.53, comparable with the penalties, as Eq 5.5 needs. The same d_outlier weighs the
// Batch RANSAC registrations of PC_new (§5.5: Eq 5.5 with penalty_icp = 1 in the match evaluation).
// **Decision** (the motion estimate; project choice, not in the thesis): §5.5.2's ICP of PC_new onto the
// object is a maximum-a-posteriori ICP (motion_icp.hpp): point-to-plane against the object's fine
// normals plus the motion model N(0, max_motion / 3) per axis, N(0, max_motion_rotation / 3) per
// rotation axis as a prior, sigma_point_movable (3 mm: sensel noise, the 2 mm EEF error per axis, the
// 2 mm fine leaf) the residual's std dev. One step's patches leave directions free (faces, symmetry
// axes); point-to-point pairs drag the pose along them. Measured with bench_movable_diagnose's oracle
// (a hypothesis started at the truth and tracked; 12 + 12 movable sessions, 88 + 97 steps): §11 pose
// error 15.8 -> 8.6 mm and 13.9 -> 10.0 mm, steps within 1 cm 40 -> 72 % and 43 -> 69 %, motion error
// 11.7 mm / 14.3 deg -> 8.5 mm / 7.6 deg (docs/accuracy.md "Session 6: movable").
// sigma_point_movable = 0 keeps the thesis's point-to-point ICP (through ops_).
// **Decision** (new hypotheses per object; project choice, not in the thesis): Batch RANSAC's hypotheses
// of a step are taken at most max_fresh_per_object_movable (3) per object, best first, the first valid
// step's np (the initial state) included. Eq 5.6 protects the hypotheses of the first valid step (they
// carry the most points): a hypothesis born later starts at penalty_pts = 0.8 and needs a wt_cont
// 5-20 % above theirs to overtake, while the maps' wt_cont differ by 1-3 % (each step's patch is fitted
// to every hypothesis' object by its own motion estimate). So what the first step admits decides most
// runs, and the np best registrations of one step's points were near-copies of a few objects: the true
// object was in the state at 3 of 8 first steps (bench_movable_diagnose --part run, 12 + 12 sessions;
// docs/accuracy.md "Session 7: movable"). With at most 3 per object, >= 34 objects enter the first
// state and >= 7 each later step; the true object's map then competes at equal penalty_pts.
// **Decision** (geometric candidates; project choice, not in the thesis): the movable method's Batch
// RANSAC takes geometric_registrations_movable (25) of its R registrations per triplet from candidates
// chosen by geometry (geometric_triples.hpp), its own parameter beside the static methods'
// geometric_registrations. Measured (docs/accuracy.md "Session 8: movable"; 12 + 12 movable sessions, 45
// objects, two random streams): correct run-steps of 120 from a mean of 34 at 0 (the thesis's FPFH-pruned
// draws) to 60 at 25 (10 and 50: 42-47), 58-75 % at step 9 instead of 33-50 %; the true object is then
// near its pose in the state at all but 4 of 235 run-steps, and what is left is a near shape of the same
// first-step cohort fitting the patches 1-2 % better. Under the thesis's protocol (20 objects, pitcher and
// beer bottle) 131 instead of 109 of 160 run-steps. One step's patch also fits some wrong poses of the
// right object: the end-to-end floor's blocks seed 42 keeps such a first-step pose (70 mm) through Eq 5.6
// (tests/recognition/test_bricpsf_movable_ranking.cpp).
// Near-identical evolved hypotheses keep only the oldest, as in bricpsf (hypothesis_state.hpp).
// A step with no more than min_valid_points new points, or StepInput::valid false, keeps the state
// (the object is taken as not moved); its history records the step unchanged.

#include <cmath>
#include <utility>

#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/hypothesis_state.hpp"
#include "core/recognition/motion_icp.hpp"
#include "core/recognition/movable_motion.hpp"

namespace haptoscope::recognition::detail {
namespace {

class BricpsfMovable final : public Recognizer {
 public:
  BricpsfMovable(const database::Database& db, const RecognitionParams& params, std::uint64_t seed,
                 const HypothesisOps& ops)
      : db_(db), params_(params), ransac_params_(params), base_(base_seed(seed, params)), ops_(ops) {
    ransac_params_.use_free_space = false;  // §5.5: free space is not used
    ransac_params_.num_triplets = params.num_triplets_movable;
    ransac_params_.d_outlier = params.d_outlier_movable;  // Eq 5.5's wt_cont scale (Decision above)
    ransac_params_.geometric_registrations = params.geometric_registrations_movable;  // Decision above
    eval_ = evaluation_params(ransac_params_);
    icp_ = movable_icp_params(params);
    motion_icp_ = motion_icp_params(params, icp_);
  }

  StepOutput step(const StepInput& input, const std::atomic<bool>* cancel) override {
    const auto t0 = Clock::now();
    StepOutput out;
    out.step = input.step;
    const bool enough =
        input.new_points != nullptr && static_cast<int>(input.new_points->size()) > params_.min_valid_points;
    if (!input.valid || !enough) {  // invalid step: the state stays (history records the step)
      record_step(state_, input.step, ids_);
      return finish_step(out, state_, t0);
    }
    const geometry::Cloud& pc_new = *input.new_points;
    contributed_.push_back({input.step, contributed_total() + static_cast<long long>(pc_new.size())});

    // Motion estimate and map update of every hypothesis.
    std::vector<TrackedHypothesis> evolved = state_;
    std::vector<double> pen_icp(evolved.size(), 1.0), icp_ms(evolved.size(), 0.0),
        eval_ms(evolved.size(), 0.0);
    const bool done = parallel_for(static_cast<int>(evolved.size()), cancel, [&](int i) {
      const auto k = static_cast<std::size_t>(i);
      TrackedHypothesis& th = evolved[k];
      Hypothesis& h = th.hypothesis;
      const auto ta = Clock::now();
      const IcpResult r = estimate_motion(h, pc_new);
      pen_icp[k] = icp_penalty(h.T_world_object, r.T_world_object, params_.max_motion,
                               params_.max_motion_rotation, params_.penalty_icp);
      h.T_world_object = r.T_world_object;  // T_k <- dT T_k
      geometry::Cloud merged;
      merged.reserve(th.map.size() + pc_new.size());
      for (const geometry::Vec3& p : th.map) merged.push_back(r.correction * p);  // dT map
      merged.insert(merged.end(), pc_new.begin(), pc_new.end());                  // ∪ PC_new
      th.map = geometry::voxel_grid_filter(merged, params_.voxel_leaf);
      const auto tb = Clock::now();
      h.evaluation = ops_.evaluate(db_, h.object, h.T_world_object, {th.map, {}, nullptr}, eval_);  // Eq 5.2
      h.origin = HypothesisOrigin::evolved;
      icp_ms[k] = std::chrono::duration<double, std::milli>(tb - ta).count();
      eval_ms[k] = ms_since(tb);
      HypothesisStepRecord record;
      record.step = input.step;
      record.icp_correction = r.correction;
      th.history.push_back(record);
    });
    for (std::size_t k = 0; k < evolved.size(); ++k) {
      out.times.icp_ms += icp_ms[k];
      out.times.evaluation_ms += eval_ms[k];
    }
    if (!done) return cancel_step(out, state_, t0);

    // New hypotheses from Batch RANSAC on PC_new,t; their map is PC_new,t.
    const geometry::Cloud no_free;
    BatchRansacInput ransac_input{pc_new, no_free, input.viewpoints};
    if (params_.tactile_image_features && input.new_point_features != nullptr &&
        input.new_point_features->size() == pc_new.size())
      ransac_input.features = input.new_point_features;  // §9.1: each image's own FPFH
    ransac_input.ops = &ops_;
    ransac_input.keep = params_.num_hypotheses;                           // only the best np are used
    ransac_input.keep_per_object = params_.max_fresh_per_object_movable;  // Decision above
    RansacRun run =
        run_ransac(ransac_input, db_, ransac_params_, ransac_seed(base_, input.step), cancel, out.times);
    if (run.stats.cancelled) return cancel_step(out, state_, t0);
    const auto te = Clock::now();
    std::vector<TrackedHypothesis> fresh =
        as_tracked(std::move(run.hypotheses), input.step, static_cast<std::size_t>(params_.num_hypotheses));
    const geometry::Cloud new_map = geometry::voxel_grid_filter(pc_new, params_.voxel_leaf);
    for (TrackedHypothesis& th : fresh) {
      th.map = new_map;
      th.hypothesis.evaluation = ops_.evaluate(db_, th.hypothesis.object, th.hypothesis.T_world_object,
                                               {th.map, {}, nullptr}, eval_);
    }

    // Eq 5.6 over all hypotheses weighed this step, then Eq 5.5.
    std::vector<int> sizes;
    sizes.reserve(evolved.size() + fresh.size());
    for (const auto& th : evolved) sizes.push_back(contributed_since(th.hypothesis.origin_step));
    sizes.insert(sizes.end(), fresh.size(), static_cast<int>(pc_new.size()));
    const std::vector<double> pen_pts =
        points_penalties(sizes, params_.penalty_pts_min, params_.penalty_pts_max);
    const auto weigh = [](Hypothesis& h, double penalty_pts, double penalty_icp) {
      Evaluation& ev = h.evaluation;
      ev.weight = movable_weight(penalty_pts, penalty_icp, ev.wt_cont);  // Eq 5.5
      ev.log_weight = std::log(ev.weight);  // wt_cont >= e^-1 (Eq 4.1 errors <= 1): no underflow
    };
    for (std::size_t k = 0; k < evolved.size(); ++k) weigh(evolved[k].hypothesis, pen_pts[k], pen_icp[k]);
    for (std::size_t k = 0; k < fresh.size(); ++k)
      weigh(fresh[k].hypothesis, pen_pts[evolved.size() + k], 1.0);
    out.times.evaluation_ms += ms_since(te);
    evolved = drop_near_duplicates(std::move(evolved));  // see hypothesis_state.hpp (§5.3.1)
    sort_ranked(fresh);

    const Split split = psi_split(params_);
    std::vector<TrackedHypothesis> next =
        resample(std::move(evolved), split.evolved, std::move(fresh), split.fresh);
    record_step(next, input.step, ids_);
    state_ = std::move(next);
    return finish_step(out, state_, t0);
  }

  Method method() const override { return Method::bricpsf_movable; }

 private:
  // The motion estimate of one hypothesis (see the Decision above): the MAP ICP of motion_icp.hpp, or
  // with sigma_point_movable = 0 the thesis's point-to-point ICP through ops_ (icp.hpp).
  [[nodiscard]] IcpResult estimate_motion(const Hypothesis& h, const geometry::Cloud& pc_new) const {
    if (params_.sigma_point_movable <= 0.0) return ops_.refine(db_, h.object, pc_new, h.T_world_object, icp_);
    const database::DatabaseObject& o = db_.objects[static_cast<std::size_t>(h.object)];
    return align_motion_icp(pc_new, o.fine_tree, o.model.fine_normals, h.T_world_object, motion_icp_);
  }

  // Eq 5.6's pts (see the Decision above): contributed_ holds (step, total |PC_new| up to and
  // including that valid step), in step order.
  [[nodiscard]] long long contributed_total() const {
    return contributed_.empty() ? 0 : contributed_.back().second;
  }
  [[nodiscard]] int contributed_since(int origin_step) const {
    long long before = 0;
    for (const auto& [step, total] : contributed_) {
      if (step >= origin_step) break;
      before = total;
    }
    return static_cast<int>(contributed_total() - before);
  }

  const database::Database& db_;
  RecognitionParams params_;
  RecognitionParams ransac_params_;  // free space off, N = num_triplets_movable
  EvaluationParams eval_;
  IcpParams icp_;
  MotionIcpParams motion_icp_;
  std::uint64_t base_;
  const HypothesisOps& ops_;
  IdCounter ids_;
  std::vector<TrackedHypothesis> state_;
  std::vector<std::pair<int, long long>> contributed_;
};

}  // namespace

std::unique_ptr<Recognizer> make_bricpsf_movable(const database::Database& db,
                                                 const RecognitionParams& params, std::uint64_t seed,
                                                 const HypothesisOps& ops) {
  return std::make_unique<BricpsfMovable>(db, params, seed, ops);
}

}  // namespace haptoscope::recognition::detail

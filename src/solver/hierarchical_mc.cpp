// Hierarchical Monte Carlo radiosity: rays are traced in parallel, then refined in rounds
// (parallel descent, then the oracle evaluations and splits it asked for, in a fixed order),
// so the result is the same for any number of threads.
#include "solver/hierarchical_mc.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/random.h"
#include "core/sampling.h"
#include "core/stopwatch.h"
#include "solver/decision_table.h"
#include "solver/interaction_sampler.h"
#include "solver/linear_source.h"
#include "solver/solver_common.h"

namespace radmesh {

using solver_detail::InteractionSampler;
using solver_detail::KernelScratch;
using solver_detail::pairKey;
using solver_detail::RefinementLimits;
using solver_detail::refinementThreshold;
using solver_detail::SkyLight;
using solver_detail::strongestSource;

namespace {

using Clock = std::chrono::steady_clock;

/// One radiosity ray on its way down the two hierarchies.
struct RayState {
  ElementId receiver = kNoElement;  ///< current receiver element (kNoElement: ray lost)
  ElementId source = kNoElement;    ///< current source element
  Vec3 origin, hit;                 ///< ray ends, on the source and on the receiver
  Rgb power;                        ///< the power the ray carries
  enum : std::uint8_t { Lost, Descending, NeedsOracle, NeedsSplit, Accepted } state = Lost;
  ElementId splitRequest = kNoElement;
};

class Solver {
 public:
  Solver(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options, const CancelToken* cancel)
      : mesh_(mesh),
        visibility_(visibility),
        options_(options),
        mc_(options.monteCarlo),
        cancel_(cancel),
        arena_(workerThreads(options.threads)),
        sampler_(mesh, visibility, options),
        limits_(mesh, options),
        sky_(mesh, visibility, options) {
    needsKernel_ = sampler_.needsKernelSamples();
    stats_.threads = workerThreads(options.threads);
  }

  Solution run(const ProgressCallback& progress) {
    const auto start = Clock::now();
    arena_.execute([&] {
      initialiseSources();
      runIterations(progress);
    });
    stats_.secondsTotal = secondsSince(start);
    stats_.leaves = mesh_.leafCount();
    stats_.elementBudgetReached = limits_.budgetReached();
    stats_.skyRays = sky_.rays();
    stats_.radiosityRays += sky_.rays();
    // Memory per leaf: the mesh's own arrays plus the solver's per-element radiosity arrays
    // (B, shooting, received, and H_sky with a sky), counted over all elements (interior ones
    // included).
    stats_.bytesPerLeaf =
        mesh_.bytesPerLeaf() + static_cast<double>(sizeof(Rgb) * (3 * mesh_.elementCount() + skyIrradiance_.size())) /
                                   static_cast<double>(std::max<std::size_t>(mesh_.leafCount(), 1));
    mesh_.storeRadiosity(radiosity_);
    return {std::move(radiosity_), stats_};
  }

 private:
  /// B = the sources before the first iteration: E, and with a sky ρ·H_sky (solver/sky.h),
  /// estimated here once for every element so that it is shot with the emitted power; then the
  /// threshold, whose scale counts the sky-lit patches. Timed as part of the solve.
  void initialiseSources() {
    const std::size_t n = mesh_.elementCount();
    if (sky_.active()) {
      const auto t0 = Clock::now();
      sky_.estimateAll(skyIrradiance_);
      stats_.secondsTrace += secondsSince(t0);
    }
    stats_.threshold = refinementThreshold(mesh_.scene(), options_, strongestSource(mesh_, skyIrradiance_));
    radiosity_.resize(n);
    shooting_.resize(n);
    received_.resize(n);
    for (ElementId e = 0; e < n; ++e) radiosity_[e] = source(e);
    for (ElementId e = 0; e < n; ++e) {
      const Material& m = mesh_.material(e);
      stats_.emittedPower += (m.emission * mesh_.area(e)).maxComponent();
      sourcePower_ += (radiosity_[e] * mesh_.area(e)).maxComponent();
      if (sky_.active()) stats_.skyPower += (m.reflectance * skyIrradiance_[e] * mesh_.area(e)).maxComponent();
    }
  }

  /// The element's own source radiosity: E, plus ρ·H_sky with a sky. (Without a sky exactly E,
  /// so a run without --sky is bit for bit what it was.)
  Rgb source(ElementId e) const {
    const Material& m = mesh_.material(e);
    if (skyIrradiance_.empty()) return m.emission;
    return m.emission + m.reflectance * skyIrradiance_[e];
  }

  void runIterations(const ProgressCallback& progress) {
    // Incremental phase: shoot the unshot radiosity until little is left. The sources are the
    // emitters and, with a sky, the elements it lights (sourcePower_ is their power).
    std::vector<Rgb> unshot = radiosity_;
    const int planned = mc_.iterations + mc_.averagingIterations;
    for (int it = 0; it < mc_.iterations; ++it) {
      checkCancel();
      const double unshotPower = power(unshot);
      if (unshotPower <= mc_.unshotFraction * sourcePower_ || unshotPower <= 0) break;
      const auto rays = static_cast<std::uint64_t>(std::ceil(static_cast<double>(mc_.rays) * unshotPower / sourcePower_));
      shooting_ = unshot;
      shoot(std::max<std::uint64_t>(rays, 1));
      // ΔB = ρ · H on the leaves; B += ΔB; the next iteration shoots ΔB.
      std::vector<Rgb> gathered = pushReceived();
      unshot.assign(mesh_.elementCount(), Rgb{});
      for (ElementId e = 0; e < mesh_.elementCount(); ++e) {
        if (!mesh_.isLeaf(e)) continue;
        unshot[e] = mesh_.material(e).reflectance * gathered[e];
        radiosity_[e] += unshot[e];
      }
      pull(radiosity_);
      pull(unshot);
      ++stats_.iterations;
      if (progress) progress(stats_.iterations, planned, mesh_.leafCount());
    }
    stats_.unshotPowerLeft = power(unshot);

    // Averaging phase: regular Jacobi steps B' = E + ρ·T(B) from the running average,
    // averaged in. Each is an independent estimate whose variance falls as 1/rays, so each is
    // weighted by its rays (the incremental phase's by the first iteration's): with equal
    // rays this is the plain mean, and the noise falls as 1/sqrt(count). An iteration shoots
    // at least raysPerLeaf per leaf, so a finer mesh is not a noisier one.
    double weight = static_cast<double>(mc_.rays);
    for (int it = 0; it < mc_.averagingIterations; ++it) {
      checkCancel();
      const std::uint64_t rays = averagingRays(mc_, mesh_.leafCount());
      shooting_ = radiosity_;
      shoot(rays);
      std::vector<Rgb> gathered = pushReceived();
      weight += static_cast<double>(rays);
      const double share = static_cast<double>(rays) / weight;  // exactly 1/count with equal rays
      for (ElementId e = 0; e < mesh_.elementCount(); ++e) {
        if (!mesh_.isLeaf(e)) continue;
        const Rgb estimate = source(e) + mesh_.material(e).reflectance * gathered[e];
        radiosity_[e] += (estimate - radiosity_[e]) * share;
      }
      pull(radiosity_);
      ++stats_.iterations;
      if (progress) progress(stats_.iterations, planned, mesh_.leafCount());
    }
  }

  void checkCancel() const {
    if (cancel_) cancel_->check();
  }

  double power(const std::vector<Rgb>& b) const {
    double sum = 0;
    for (ElementId e = 0; e < mesh_.elementCount(); ++e)
      if (mesh_.isLeaf(e)) sum += (b[e] * mesh_.area(e)).maxComponent();
    return sum;
  }

  /// Irradiance H per leaf: the sum of what was deposited on it and on all its ancestors.
  /// Parents have smaller ids than their children, so one pass in id order pushes down.
  std::vector<Rgb> pushReceived() {
    std::vector<Rgb> pushed(mesh_.elementCount());
    for (ElementId e = 0; e < mesh_.elementCount(); ++e) {
      const ElementId p = mesh_.parent(e);
      pushed[e] = received_[e] + (p == kNoElement ? Rgb{} : pushed[p]);
    }
    std::fill(received_.begin(), received_.end(), Rgb{});
    return pushed;
  }

  /// Interior values become area-weighted averages of their children (reverse id order).
  void pull(std::vector<Rgb>& b) const {
    for (ElementId e = static_cast<ElementId>(mesh_.elementCount()); e-- > 0;) {
      if (mesh_.isLeaf(e)) continue;
      Rgb sum;
      const ElementId c = mesh_.firstChild(e);
      for (int k = 0; k < 4; ++k) sum += b[c + k] * mesh_.area(c + k);
      b[e] = sum * (1.0 / mesh_.area(e));
    }
  }

  /// Shoots `rays` rays from the leaves in proportion to their shooting power A·B (max
  /// channel), stratified over the cumulative distribution; each ray deposits on the leaf of
  /// its accepted receiver that contains its hit point.
  void shoot(std::uint64_t rays) {
    const std::vector<ElementId> leaves = mesh_.leaves();
    std::vector<double> cdf(leaves.size() + 1, 0.0);
    for (std::size_t i = 0; i < leaves.size(); ++i)
      cdf[i + 1] = cdf[i] + (shooting_[leaves[i]] * mesh_.area(leaves[i])).maxComponent();
    const double total = cdf.back();
    if (!(total > 0)) return;
    // The shooting radiosity's slope inside every leaf, for the rays' power at their origins.
    if (mc_.linearSources) {
      gradients_ = radiosityGradients(mesh_, leaves, shooting_, SlopeLimit::NonNegative);
      densities_ = linearDensities(mesh_, leaves, gradients_, shooting_);
    } else {
      gradients_.assign(leaves.size(), RadiosityGradient{});
    }
    // The decision table is NOT cleared: one decision per element pair for the whole solve.
    // Redrawn every iteration, a pair split as soon as any one of its noisy draws exceeded ε,
    // so the mesh grew with the iteration count (mi on the Cornell box: 810 leaves at
    // --average 1, 1161 at 16; issue 9).
    ++iterationSalt_;
    constexpr std::uint64_t kBatch = 1 << 16;
    std::vector<RayState> batch;
    for (std::uint64_t first = 0; first < rays; first += kBatch) {
      checkCancel();
      const std::uint64_t count = std::min(kBatch, rays - first);
      batch.assign(count, RayState{});
      auto t0 = Clock::now();
      tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, count, 256), [&](const auto& range) {
        for (std::uint64_t k = range.begin(); k != range.end(); ++k) traceRay(first + k, rays, leaves, cdf, batch[k]);
      });
      stats_.secondsTrace += secondsSince(t0);
      stats_.radiosityRays += count;
      refineBatch(batch);
      t0 = Clock::now();
      // The power goes to the current leaf below the accepted receiver that holds the hit
      // point, not to the accepted element: a coarse deposit would be pushed evenly over its
      // leaves, flattening the variation inside it (the largest error of adaptive meshes,
      // issue 9), and in Monte Carlo a ray costs the same at any level. The lookups are
      // independent (the mesh does not change here), so they run in parallel; the deposits
      // are then summed in ray order, so the sums do not depend on the thread count.
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, batch.size(), 1024), [&](const auto& range) {
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
          RayState& ray = batch[k];
          if (ray.state == RayState::Accepted) ray.receiver = mesh_.leafContaining(ray.receiver, ray.hit);
        }
      });
      for (const RayState& ray : batch)
        if (ray.state == RayState::Accepted) received_[ray.receiver] += ray.power * (1.0 / mesh_.area(ray.receiver));
      stats_.secondsRefine += secondsSince(t0);
    }
  }

  void traceRay(std::uint64_t index, std::uint64_t rays, const std::vector<ElementId>& leaves, const std::vector<double>& cdf,
                RayState& ray) const {
    RandomStream rng(options_.seed, iterationSalt_, index);
    // Stratified choice of the source leaf: ray `index` samples the index-th slice of the CDF.
    const double total = cdf.back();
    const double target = (static_cast<double>(index) + rng.uniform()) / static_cast<double>(rays) * total;
    const std::size_t i = std::min<std::size_t>(
        static_cast<std::size_t>(std::upper_bound(cdf.begin() + 1, cdf.end(), target) - cdf.begin() - 1), leaves.size() - 1);
    const ElementId leaf = leaves[i];
    const double weight = cdf[i + 1] - cdf[i];
    if (!(weight > 0)) return;
    // The origin: uniform on a flat leaf; on a sloped one with density ∝ its linear radiosity,
    // so that every ray still carries the leaf's mean power A·B̄.
    const RadiosityGradient& slope = gradients_[i];
    const Rgb& mean = shooting_[leaf];
    Vec3 origin;
    Rgb b = mean;
    if (slope.flat()) {
      const double u1 = rng.uniform(), u2 = rng.uniform();
      origin = mesh_.samplePoint(leaf, u1, u2);
    } else {
      const std::array<double, 6> u{rng.uniform(), rng.uniform(), rng.uniform(),
                                    rng.uniform(), rng.uniform(), rng.uniform()};
      origin = sampleLinearDensity(mesh_, leaf, densities_[i], u);
      // The channels in their proportions at the origin, the sum kept at the mean's: the
      // density follows the channel sum, each channel's expectation is its own A·B̄.
      const Rgb atOrigin = slope.at(mean, origin - mesh_.centroid(leaf));
      const double sum = atOrigin.sum();
      if (sum > 0) b = atOrigin * (mean.sum() / sum);
    }
    const Vec3& n = mesh_.normal(leaf);
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const Vec3 direction = cosineDirection(n, u1, u2);
    const SurfaceHit hit = visibility_.closestHit(origin, n, direction);
    if (!hit.valid() || !hit.frontFacing) return;  // escaped or hit a back side: absorbed
    // Power of the leaf A·B̄ divided by its probability weight/total and the ray count.
    ray.power = b * (mesh_.area(leaf) * total / (weight * static_cast<double>(rays)));
    ray.origin = origin;
    ray.hit = hit.point;
    ray.receiver = mesh_.topElement(hit.patch);
    ray.source = mesh_.topElement(mesh_.patch(leaf));
    ray.state = RayState::Descending;
  }

  /// Error of the interaction, for oracles that need no kernel samples (inline, cheap).
  Refinement decideWithoutSamples(ElementId receiver, ElementId source) const {
    const OracleQuery q = sampler_.query(receiver, source, shooting_[source].maxComponent());
    return decideRefinement(sampler_.error(q), stats_.threshold, q.receiverArea, q.sourceArea,
                            limits_.splitLimits(mesh_, receiver, source));
  }

  /// Oracle evaluation with N kernel samples, made once per pair for the whole solve (the
  /// table keeps it), with samples that depend only on (seed, pair), not on the iteration.
  Refinement decideWithSamples(ElementId receiver, ElementId source, KernelScratch& scratch) const {
    constexpr std::uint64_t kDecisionStream = 0;
    const std::span<const double> kernel = sampler_.sampleKernel(receiver, source, kDecisionStream, scratch);
    OracleQuery q = sampler_.query(receiver, source, shooting_[source].maxComponent());
    q.kernel = kernel;
    return decideRefinement(sampler_.error(q), stats_.threshold, q.receiverArea, q.sourceArea,
                            limits_.splitLimits(mesh_, receiver, source));
  }

  /// Moves a ray down both hierarchies as far as known decisions and existing children allow.
  /// Per-thread memo of cheap (sample-free) decisions: the power oracle's decision for a pair
  /// is a pure function of the pair within an iteration, and every ray re-walks the same top
  /// levels, so a small direct-mapped cache saves most of the form-factor estimates. Results do
  /// not depend on what is cached.
  struct CheapDecisionCache {
    static constexpr std::size_t kSlots = 1 << 12;
    std::vector<std::uint64_t> keys = std::vector<std::uint64_t>(kSlots, ~std::uint64_t{0});
    std::vector<Refinement> values = std::vector<Refinement>(kSlots, Refinement::Accept);
    std::uint64_t iteration = ~std::uint64_t{0};
  };

  Refinement cheapDecision(ElementId receiver, ElementId source, CheapDecisionCache& cache) const {
    if (cache.iteration != iterationSalt_) {
      std::fill(cache.keys.begin(), cache.keys.end(), ~std::uint64_t{0});
      cache.iteration = iterationSalt_;
    }
    const std::uint64_t key = pairKey(receiver, source);
    const std::size_t slot = static_cast<std::size_t>(mix64(key)) & (CheapDecisionCache::kSlots - 1);
    if (cache.keys[slot] == key) return cache.values[slot];
    const Refinement decision = decideWithoutSamples(receiver, source);
    cache.keys[slot] = key;
    cache.values[slot] = decision;
    return decision;
  }

  void advance(RayState& ray, CheapDecisionCache& cheap) const {
    for (;;) {
      Refinement decision;
      if (needsKernel_) {
        const std::uint8_t known = table_.find(pairKey(ray.receiver, ray.source));
        if (known == DecisionTable::kAbsent || known == DecisionTable::kPending) {
          ray.state = RayState::NeedsOracle;
          return;
        }
        decision = static_cast<Refinement>(known);
      } else {
        decision = cheapDecision(ray.receiver, ray.source, cheap);
      }
      if (decision == Refinement::Accept) {
        ray.state = RayState::Accepted;
        return;
      }
      ElementId& side = decision == Refinement::SplitReceiver ? ray.receiver : ray.source;
      const Vec3& point = decision == Refinement::SplitReceiver ? ray.hit : ray.origin;
      if (mesh_.isLeaf(side)) {
        // Over the element budget a cached split decision is accepted as it is (no split).
        if (limits_.budgetReached()) {
          ray.state = RayState::Accepted;
          return;
        }
        ray.state = RayState::NeedsSplit;
        ray.splitRequest = side;
        return;
      }
      side = mesh_.childContaining(side, point);
    }
  }

  /// Rounds of: parallel descent of the rays still on their way; then, serially in ray order,
  /// the oracle evaluations and splits they asked for (evaluations in parallel, splits in id
  /// order). Every round's outcome is independent of the thread count.
  void refineBatch(std::vector<RayState>& batch) {
    active_.clear();
    for (std::uint32_t k = 0; k < batch.size(); ++k)
      if (batch[k].state == RayState::Descending) active_.push_back(k);
    while (!active_.empty()) {
      auto t0 = Clock::now();
      auto descend = [&](const tbb::blocked_range<std::size_t>& range) {
        CheapDecisionCache& cheap = cheapCaches_.local();
        for (std::size_t k = range.begin(); k != range.end(); ++k) advance(batch[active_[k]], cheap);
      };
      // Late rounds move only a few rays: not worth waking the other workers.
      constexpr std::size_t kParallelRays = 2048;
      if (active_.size() < kParallelRays)
        descend(tbb::blocked_range<std::size_t>(0, active_.size()));
      else
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, active_.size(), 512), descend);
      pairs_.clear();
      splits_.clear();
      splitRequested_.resize(mesh_.elementCount(), 0);
      std::size_t kept = 0;
      for (const std::uint32_t k : active_) {
        const RayState& ray = batch[k];
        if (ray.state == RayState::Accepted) continue;
        if (ray.state == RayState::NeedsOracle) {
          const std::uint64_t key = pairKey(ray.receiver, ray.source);
          if (table_.insertPending(key)) pairs_.push_back(key);
        } else if (!splitRequested_[ray.splitRequest]) {
          splitRequested_[ray.splitRequest] = 1;
          splits_.push_back(ray.splitRequest);
        }
        active_[kept++] = k;
      }
      active_.resize(kept);
      stats_.secondsRefine += secondsSince(t0);
      if (kept == 0) return;

      t0 = Clock::now();
      decisions_.resize(pairs_.size());
      auto evaluate = [&](const tbb::blocked_range<std::size_t>& range) {
        KernelScratch& scratch = scratch_.local();
        for (std::size_t k = range.begin(); k != range.end(); ++k)
          decisions_[k] = decideWithSamples(static_cast<ElementId>(pairs_[k] >> 32),
                                            static_cast<ElementId>(pairs_[k] & 0xFFFFFFFFu), scratch);
      };
      // Many rounds ask for only a few pairs; waking the other workers for those costs more
      // than it saves (measured: the oracle phase ran slower on 2 threads than on 1).
      constexpr std::size_t kParallelPairs = 64;
      if (pairs_.size() < kParallelPairs)
        evaluate(tbb::blocked_range<std::size_t>(0, pairs_.size()));
      else
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs_.size(), 8), evaluate);
      for (std::size_t k = 0; k < pairs_.size(); ++k) table_.assign(pairs_[k], decisions_[k]);
      stats_.oracleEvaluations += pairs_.size();
      stats_.oracleShadowRays += pairs_.size() * static_cast<std::uint64_t>(options_.kernelSamples);
      stats_.secondsOracle += secondsSince(t0);

      t0 = Clock::now();
      std::sort(splits_.begin(), splits_.end());
      newChildren_.clear();
      for (const ElementId e : splits_) {
        splitRequested_[e] = 0;
        // Serial and in id order, so where the budget stops refinement is thread-independent.
        if (!limits_.admitSplit(mesh_)) continue;
        const ElementId first = mesh_.split(e);
        for (int k = 0; k < 4; ++k) {
          // Children start with their parent's values: the push-down of a uniform element.
          radiosity_.push_back(radiosity_[e]);
          shooting_.push_back(shooting_[e]);
          received_.push_back(Rgb{});
          newChildren_.push_back(first + static_cast<ElementId>(k));
        }
        ++stats_.splits;
      }
      stats_.secondsRefine += secondsSince(t0);
      if (sky_.active() && !newChildren_.empty()) skyForChildren();
    }
  }

  /// Children of this round's splits get their own sky irradiance (solver/sky.h) rather than
  /// their parent's: the sky's direct light is what an ambient-occlusion-like bake shows, and it
  /// varies inside a parent (darker beside a wall), which an inherited value would flatten. A
  /// child's B takes its own ρ·H_sky in place of the parent's; the difference is not added to the
  /// unshot radiosity (it could be negative, and the shooting CDF needs A·B >= 0): its area
  /// average over the four children is zero in expectation (the parent's estimate is the mean of
  /// the children's), so only its zero-mean noise goes unshot in the incremental phase, and the
  /// averaging iterations, whose estimates start from each leaf's own source, propagate it.
  void skyForChildren() {
    const auto t0 = Clock::now();
    sky_.estimate(newChildren_, skyIrradiance_);
    for (const ElementId c : newChildren_) {
      const ElementId p = mesh_.parent(c);
      radiosity_[c] += mesh_.material(c).reflectance * (skyIrradiance_[c] - skyIrradiance_[p]);
    }
    stats_.secondsTrace += secondsSince(t0);
  }

  RadiosityMesh& mesh_;
  const Visibility& visibility_;
  const SolverOptions& options_;
  const MonteCarloOptions& mc_;
  const CancelToken* cancel_;
  tbb::task_arena arena_;
  InteractionSampler sampler_;
  RefinementLimits limits_;  ///< min area, max depth, element budget
  SkyLight sky_;             ///< Scene::sky's irradiance estimates
  bool needsKernel_ = false;
  std::uint64_t iterationSalt_ = 0;
  SolverStats stats_;
  /// Σ A·(E + ρ·H_sky) over the top elements (max channel): what the first iteration shoots.
  double sourcePower_ = 0;
  std::vector<Rgb> skyIrradiance_;      ///< H_sky per element; empty without a sky
  std::vector<ElementId> newChildren_;  ///< children created in this refinement round
  std::vector<Rgb> radiosity_;          ///< B per element (leaves authoritative, interiors pulled)
  std::vector<Rgb> shooting_;           ///< radiosity propagated in the current iteration
  std::vector<Rgb> received_;           ///< irradiance deposited per element in this iteration
  std::vector<RadiosityGradient> gradients_;  ///< slope of shooting_ per leaf of this shoot()
  std::vector<LinearDensity> densities_;      ///< and its corner values, for the ray origins
  DecisionTable table_;                 ///< oracle decisions, kept for the whole solve
  std::vector<std::uint32_t> active_;   ///< rays of the batch still descending
  std::vector<std::uint64_t> pairs_;    ///< pairs to evaluate this round
  std::vector<Refinement> decisions_;
  std::vector<ElementId> splits_;  ///< elements to split this round
  std::vector<std::uint8_t> splitRequested_;
  tbb::enumerable_thread_specific<KernelScratch> scratch_;
  tbb::enumerable_thread_specific<CheapDecisionCache> cheapCaches_;
};

}  // namespace

Solution solveHierarchicalMonteCarlo(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                                     const ProgressCallback& progress, const CancelToken* cancel) {
  validate(options);
  Solver solver(mesh, visibility, options, cancel);
  return solver.run(progress);
}

}  // namespace radmesh

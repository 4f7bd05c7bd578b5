// Hierarchical radiosity by gathering: link refinement in rounds (parallel link evaluation over
// a fixed list, serial splits in id order), then Jacobi gathering with push-pull. No global
// state; the result is a pure function of the options for any thread count.
#include "solver/gathering.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <variant>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/stopwatch.h"
#include "solver/interaction_sampler.h"
#include "solver/solver_common.h"

namespace radmesh {

using solver_detail::FormFactorEstimate;
using solver_detail::InteractionSampler;
using solver_detail::KernelScratch;
using solver_detail::RefinementLimits;
using solver_detail::refinementThreshold;
using solver_detail::SkyLight;
using solver_detail::strongestSource;
namespace {

using Clock = std::chrono::steady_clock;

/// A link waiting for its evaluation.
struct Candidate {
  ElementId receiver, source;
};

/// What evaluating a candidate gave (computed in parallel, applied serially).
struct Evaluation {
  Refinement decision = Refinement::Accept;
  double formFactor = 0;
  double formFactorVariance = 0;
  double errorPerRadiosity = 0;
  int shadowRays = 0;  ///< the oracle's and the form factor's
};

/// A link the oracle refined: the element to split is the receiver or the source.
struct Refined {
  Candidate link;
  Refinement decision;
};

class Gatherer {
 public:
  Gatherer(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options, const CancelToken* cancel)
      : mesh_(mesh),
        options_(options),
        gathering_(options.gathering),
        cancel_(cancel),
        arena_(workerThreads(options.threads)),
        sampler_(mesh, visibility, options),
        limits_(mesh, options),
        sky_(mesh, visibility, options) {
    const Scene& scene = mesh.scene();
    // Coplanar patches (a tessellated floor) must not link: their kernel is 0 but rounding
    // puts corners ~1e-16 off the plane. A scene-relative tolerance separates the two.
    planeTolerance_ = 1e-9 * std::sqrt(scene.totalArea());
    needsKernel_ = sampler_.needsKernelSamples();
    errorUnit_ = std::visit([](const auto& o) { return o.errorUnit; }, options.oracle);
    stats_.threads = workerThreads(options.threads);
  }

  Solution run(const ProgressCallback& progress, std::vector<GatherLink>* linksOut) {
    const auto start = Clock::now();
    arena_.execute([&] {
      initialiseSources();
      runPasses(progress);
    });
    stats_.secondsTotal = secondsSince(start);
    stats_.leaves = mesh_.leafCount();
    stats_.links = links_.size();
    stats_.elementBudgetReached = limits_.budgetReached();
    stats_.skyRays = sky_.rays();
    stats_.radiosityRays = sky_.rays();  // the only rays that are not oracle (kernel) rays
    // Per leaf: the mesh's arrays, the solver's per-element B, and the links.
    stats_.bytesPerLeaf =
        mesh_.bytesPerLeaf() +
        static_cast<double>(sizeof(Rgb) * (mesh_.elementCount() + skyIrradiance_.size()) + sizeof(GatherLink) * links_.size()) /
            static_cast<double>(std::max<std::size_t>(mesh_.leafCount(), 1));
    mesh_.storeRadiosity(radiosity_);
    if (linksOut) *linksOut = links_;
    return {std::move(radiosity_), stats_};
  }

 private:
  void runPasses(const ProgressCallback& progress) {
    // Initial links: every ordered pair of facing input patches, receiver-major.
    std::vector<Candidate> candidates;
    const auto patches = static_cast<ElementId>(mesh_.patchCount());
    for (ElementId i = 0; i < patches; ++i)
      for (ElementId j = 0; j < patches; ++j)
        if (i != j && facing(i, j)) candidates.push_back({i, j});
    refineCandidates(std::move(candidates));
    for (int pass = 0; pass < gathering_.passes; ++pass) {
      solve();
      if (progress) progress(pass + 1, gathering_.passes, mesh_.leafCount());
      if (pass + 1 == gathering_.passes || !recheckLinks()) break;
    }
    stats_.linksAccepted = links_.size();
    if (linkToSourceParts()) solve();
  }

  /// A link accepted before its source was split (for other links) gathers the source's mean
  /// B, weighting its parts by area; but the receiver sees them with different form factors —
  /// the parts nearer a shared edge more. Where B varies over the source that is a bias, not
  /// noise: adaptive gather left the empty Cornell box's ceiling 1.3–3.4 % dark (issue 10).
  /// Each such link becomes one link per part of its source: the source's subtree is cut
  /// where an element's children differ from it by at most kSourceVariation of its B (the
  /// area weights are then right to that fraction), and the parts' form factors split the
  /// link's own from the same samples (sampleFormFactorParts), so no link's total changes.
  /// Costs N shadow rays and N·parts Lambert sums per link, and no new leaf.
  /// Returns whether any link changed. Serial cut, parallel evaluation into fixed slots:
  /// thread-independent.
  bool linkToSourceParts() {
    const auto t0 = Clock::now();
    // Which split elements are to be replaced by their children (B is pulled: interiors hold
    // their leaves' area mean).
    const std::size_t n = mesh_.elementCount();
    std::vector<bool> descend(n, false);
    for (ElementId e = 0; e < n; ++e) {
      if (mesh_.isLeaf(e)) continue;
      const ElementId c = mesh_.firstChild(e);
      double spread = 0;
      for (ElementId k = 0; k < 4; ++k) {
        const Rgb d = radiosity_[c + k] - radiosity_[e];
        spread = std::max({spread, std::abs(d.r), std::abs(d.g), std::abs(d.b)});
      }
      descend[e] = spread > kSourceVariation * radiosity_[e].maxComponent();
    }
    std::vector<std::size_t> coarse, firstPart{0};  // links to a split source, and their parts' ranges
    std::vector<ElementId> parts, stack;
    for (std::size_t k = 0; k < links_.size(); ++k) {
      if (!descend[links_[k].source]) continue;
      coarse.push_back(k);
      stack.assign(1, links_[k].source);
      while (!stack.empty()) {  // the cut through the source's subtree, depth first
        const ElementId e = stack.back();
        stack.pop_back();
        if (!descend[e]) {
          parts.push_back(e);
          continue;
        }
        const ElementId c = mesh_.firstChild(e);
        for (ElementId child = c + 4; child-- > c;) stack.push_back(child);
      }
      firstPart.push_back(parts.size());
    }
    if (coarse.empty()) return false;
    std::vector<FormFactorEstimate> formFactors(parts.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, coarse.size(), 4), [&](const auto& range) {
      KernelScratch& scratch = scratch_.local();
      for (std::size_t c = range.begin(); c != range.end(); ++c) {
        const GatherLink& link = links_[coarse[c]];
        const std::span<const ElementId> leafParts(parts.data() + firstPart[c], firstPart[c + 1] - firstPart[c]);
        sampler_.sampleFormFactorParts(link.receiver, link.source, kFormFactorStream, leafParts,
                                       std::span<FormFactorEstimate>(formFactors.data() + firstPart[c], leafParts.size()),
                                       scratch);
      }
    });
    stats_.oracleShadowRays += static_cast<std::uint64_t>(options_.kernelSamples) * coarse.size();
    stats_.linksSpreadOverSourceParts = coarse.size();
    // The part links are appended and the links they replace dropped: the order is fixed by the
    // serial pass above.
    std::vector<bool> replaced(links_.size(), false);
    for (std::size_t c = 0; c < coarse.size(); ++c) {
      const GatherLink link = links_[coarse[c]];
      replaced[coarse[c]] = true;
      for (std::size_t p = firstPart[c]; p < firstPart[c + 1]; ++p)
        if (formFactors[p].mean != 0) {
          // The accepted link's oracle error and form-factor variance are shared out as its
          // form factor is: the error is not re-checked (this runs after the last pass), and
          // the parts' form-factor errors sum to the link's (their per-sample terms do), so
          // their σ add up to its σ (GatherLink::formFactorVariance).
          const double share = link.formFactor > 0 ? formFactors[p].mean / link.formFactor : 0.0;
          links_.push_back({link.receiver, parts[p], formFactors[p].mean, link.formFactorVariance * share * share,
                            link.source, link.errorPerRadiosity * share});
        }
    }
    std::size_t kept = 0;
    for (std::size_t k = 0; k < links_.size(); ++k)
      if (k >= replaced.size() || !replaced[k]) links_[kept++] = links_[k];
    links_.resize(kept);
    stats_.secondsOracle += secondsSince(t0);
    return true;
  }

  void checkCancel() const {
    if (cancel_) cancel_->check();
  }

  /// B = the sources before the first links: E, and with a sky ρ·H_sky (solver/sky.h) of
  /// every element; then the threshold, whose scale counts the sky-lit patches. Timed as part
  /// of the solve.
  void initialiseSources() {
    const std::size_t n = mesh_.elementCount();
    if (sky_.active()) {
      const auto t0 = Clock::now();
      sky_.estimateAll(skyIrradiance_);
      stats_.secondsTrace += secondsSince(t0);
    }
    stats_.threshold = refinementThreshold(mesh_.scene(), options_, strongestSource(mesh_, skyIrradiance_));
    radiosity_.resize(n);
    for (ElementId e = 0; e < n; ++e) radiosity_[e] = source(e);
    for (ElementId e = 0; e < n; ++e) {
      const Material& m = mesh_.material(e);
      stats_.emittedPower += (m.emission * mesh_.area(e)).maxComponent();
      if (sky_.active()) stats_.skyPower += (m.reflectance * skyIrradiance_[e] * mesh_.area(e)).maxComponent();
    }
  }

  /// The element's own source radiosity: E, plus ρ·H_sky with a sky (exactly E without one).
  Rgb source(ElementId e) const {
    const Material& m = mesh_.material(e);
    if (skyIrradiance_.empty()) return m.emission;
    return m.emission + m.reflectance * skyIrradiance_[e];
  }

  /// Some corner or the centroid of `other` strictly in front of e's plane.
  bool inFront(ElementId e, ElementId other) const {
    const Vec3 c = mesh_.centroid(e);
    const Vec3& n = mesh_.normal(e);
    if ((mesh_.centroid(other) - c).dot(n) > planeTolerance_) return true;
    for (int k = 0; k < mesh_.cornerCount(other); ++k)
      if ((mesh_.corner(other, k) - c).dot(n) > planeTolerance_) return true;
    return false;
  }
  bool facing(ElementId receiver, ElementId source) const { return inFront(receiver, source) && inFront(source, receiver); }

  /// The oracle's samples of a link are drawn from one stream for the whole solve: a re-check
  /// reuses the stored error, and a link evaluated again (after the budget stopped its split)
  /// gets the same samples and so the same decision.
  static constexpr std::uint64_t kDecisionStream = 0;
  /// The form factor of an accepted link comes from fresh samples on another stream. Taking it
  /// from the samples the oracle judged biases it low: mi and smooth accept a link when its
  /// samples look smooth, which mostly means they missed the kernel's 1/r² peak along a shared
  /// edge (issue 10: every surface of the empty Cornell box 4–22 % dark). And it is not A_j·Ḡ
  /// even then: that point kernel has infinite variance next to a shared edge, so with N samples
  /// it is typically low too (the ceiling still 3.7 % dark with mi, N = 10); the estimator is
  /// InteractionSampler::sampleFormFactor's, Lambert's closed form from each receiver point.
  static constexpr std::uint64_t kFormFactorStream = 1;
  /// linkToSourceParts: how far (relative) a source's children may differ from its mean B
  /// before a link to it is split over them.
  static constexpr double kSourceVariation = 0.01;

  /// What an oracle's error for B_j = 1 is multiplied by: B_j (max channel) for the oracles
  /// linear in it, 1 for the uniform one, whose error is an area. (Scaling the uniform oracle's
  /// areas by B_j split links from the lamp far below ε and the dim walls' not at all: 58 016
  /// leaves on the empty Cornell box at the default ε, where hmc makes 1 712.)
  double radiosityScale(ElementId source) const {
    return errorUnit_ == ErrorUnit::Area ? 1.0 : radiosity_[source].maxComponent();
  }

  Evaluation evaluate(const Candidate& c, KernelScratch& scratch) const {
    OracleQuery q = sampler_.query(c.receiver, c.source, 1);  // mi, power, smooth are linear in B_j: the error per unit radiosity
    const SplitLimits limits = limits_.splitLimits(mesh_, c.receiver, c.source);
    const double sourceRadiosity = radiosityScale(c.source);
    Evaluation result;
    if (needsKernel_) {
      q.kernel = sampler_.sampleKernel(c.receiver, c.source, kDecisionStream, scratch);
      result.shadowRays += options_.kernelSamples;
    }
    // The power and uniform oracles decide without samples (the unoccluded disc estimate, the
    // areas), so a refined link costs them no rays.
    result.errorPerRadiosity = sampler_.error(q);
    result.decision =
        decideRefinement(result.errorPerRadiosity * sourceRadiosity, stats_.threshold, q.receiverArea, q.sourceArea, limits);
    if (result.decision != Refinement::Accept) return result;
    const FormFactorEstimate f = sampler_.sampleFormFactor(c.receiver, c.source, kFormFactorStream, scratch);
    result.formFactor = f.mean;
    result.formFactorVariance = f.variance;
    result.shadowRays += options_.kernelSamples;
    return result;
  }

  /// Hanrahan's Refine, breadth-first: evaluates every candidate (in parallel), keeps the
  /// accepted ones as links, splits what the refined ones asked for and evaluates their child
  /// links next round, until none is left.
  void refineCandidates(std::vector<Candidate> candidates) {
    std::vector<Evaluation> evaluations;
    std::vector<Refined> refined;
    while (!candidates.empty()) {
      checkCancel();
      auto t0 = Clock::now();
      evaluations.resize(candidates.size());
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 16), [&](const auto& range) {
        KernelScratch& scratch = scratch_.local();
        for (std::size_t k = range.begin(); k != range.end(); ++k) evaluations[k] = evaluate(candidates[k], scratch);
      });
      stats_.secondsOracle += secondsSince(t0);
      t0 = Clock::now();
      refined.clear();
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        const Evaluation& ev = evaluations[k];
        ++stats_.oracleEvaluations;
        stats_.oracleShadowRays += static_cast<std::uint64_t>(ev.shadowRays);
        if (ev.decision != Refinement::Accept) {
          refined.push_back({candidates[k], ev.decision});
        } else if (ev.formFactor > 0 || ev.errorPerRadiosity > 0) {
          // A link with no transport and no error can never matter: dropped.
          links_.push_back({candidates[k].receiver, candidates[k].source, ev.formFactor, ev.formFactorVariance,
                            candidates[k].source, ev.errorPerRadiosity});
        }
      }
      candidates = expand(refined);
      stats_.secondsRefine += secondsSince(t0);
    }
  }

  /// Splits the elements the refined links asked for (serially, in id order; an element split
  /// earlier keeps its children) and returns the child links, in the order of `refined`. Once
  /// the element budget stops a split, the refined link itself comes back as a candidate: with
  /// no element splittable any more its next evaluation (same samples) accepts it.
  std::vector<Candidate> expand(const std::vector<Refined>& refined) {
    std::vector<ElementId> toSplit;
    for (const Refined& r : refined) {
      const ElementId e = r.decision == Refinement::SplitReceiver ? r.link.receiver : r.link.source;
      if (mesh_.isLeaf(e)) toSplit.push_back(e);
    }
    std::sort(toSplit.begin(), toSplit.end());
    toSplit.erase(std::unique(toSplit.begin(), toSplit.end()), toSplit.end());
    std::vector<ElementId> newChildren;
    for (const ElementId e : toSplit) {
      if (!limits_.admitSplit(mesh_)) break;  // serial, in id order: thread-independent
      const ElementId first = mesh_.split(e);
      // Children start with their parent's B: the push-down of a uniform element.
      for (ElementId k = 0; k < 4; ++k) {
        radiosity_.push_back(radiosity_[e]);
        newChildren.push_back(first + k);
      }
      ++stats_.splits;
    }
    if (sky_.active() && !newChildren.empty()) {
      // Each child's own sky irradiance, as in the Monte Carlo solver (hierarchical_mc.cpp,
      // skyForChildren): the sky's direct light varies inside a parent. B takes the child's
      // ρ·H_sky in place of the parent's until the next Jacobi solve recomputes it. (Timed
      // with the splits, in secondsRefine.)
      sky_.estimate(newChildren, skyIrradiance_);
      for (const ElementId c : newChildren)
        radiosity_[c] += mesh_.material(c).reflectance * (skyIrradiance_[c] - skyIrradiance_[mesh_.parent(c)]);
    }
    std::vector<Candidate> children;
    children.reserve(4 * refined.size());
    for (const Refined& r : refined) {
      const bool receiverSide = r.decision == Refinement::SplitReceiver;
      const ElementId parent = receiverSide ? r.link.receiver : r.link.source;
      if (mesh_.isLeaf(parent)) {  // over the element budget
        children.push_back(r.link);
        continue;
      }
      const ElementId first = mesh_.firstChild(parent);
      for (ElementId k = 0; k < 4; ++k) {
        const Candidate c = receiverSide ? Candidate{first + k, r.link.source} : Candidate{r.link.receiver, first + k};
        if (facing(c.receiver, c.source)) children.push_back(c);
      }
    }
    return children;
  }

  /// BF refinement: re-checks every link's stored error with the current B_j; refines those
  /// above the threshold. Returns whether any link was refined.
  bool recheckLinks() {
    const auto t0 = Clock::now();
    std::vector<Refined> refined;
    std::size_t kept = 0;
    for (const GatherLink& link : links_) {
      const double error = link.errorPerRadiosity * radiosityScale(link.source);
      const Refinement decision = decideRefinement(error, stats_.threshold, mesh_.area(link.receiver), mesh_.area(link.source),
                                                   limits_.splitLimits(mesh_, link.receiver, link.source));
      if (decision == Refinement::Accept)
        links_[kept++] = link;
      else
        refined.push_back({{link.receiver, link.source}, decision});
    }
    links_.resize(kept);
    std::vector<Candidate> children = expand(refined);
    stats_.secondsRefine += secondsSince(t0);
    if (refined.empty()) return false;
    refineCandidates(std::move(children));
    return true;
  }

  /// Jacobi gathering with push-pull until the leaves change by at most the tolerance.
  void solve() {
    const auto t0 = Clock::now();
    std::sort(links_.begin(), links_.end(), [](const GatherLink& a, const GatherLink& b) {
      return a.receiver != b.receiver ? a.receiver < b.receiver : a.source < b.source;
    });
    // Runs of links with one receiver: each run is summed by one task in link order, so the
    // sums do not depend on the threads.
    std::vector<std::size_t> runStart;
    for (std::size_t k = 0; k < links_.size(); ++k)
      if (k == 0 || links_[k].receiver != links_[k - 1].receiver) runStart.push_back(k);
    runStart.push_back(links_.size());
    const std::size_t runs = runStart.size() - 1;
    const std::size_t n = mesh_.elementCount();
    std::vector<Rgb> gathered(n), pushed(n);
    for (int it = 0; it < gathering_.maxIterations; ++it) {
      checkCancel();
      std::fill(gathered.begin(), gathered.end(), Rgb{});
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs, 64), [&](const auto& range) {
        for (std::size_t r = range.begin(); r != range.end(); ++r) {
          Rgb sum;
          for (std::size_t k = runStart[r]; k < runStart[r + 1]; ++k) sum += radiosity_[links_[k].source] * links_[k].formFactor;
          gathered[links_[runStart[r]].receiver] = sum;
        }
      });
      // Push: parents have smaller ids than their children, so one pass in id order adds the
      // gathered irradiance of every ancestor.
      // Converged when every leaf's own B changed by at most the tolerance (relative). Measured
      // against the largest B (the lamp's, 250 times the Cornell ceiling's) Jacobi stopped while
      // dim, indirectly lit leaves were still rising: it converges from below, so they came out
      // dark (issue 10: the empty Cornell box's ceiling 1–2 % low).
      double maxChange = 0, maxRelativeChange = 0;
      for (ElementId e = 0; e < n; ++e) {
        const ElementId p = mesh_.parent(e);
        pushed[e] = gathered[e] + (p == kNoElement ? Rgb{} : pushed[p]);
        if (!mesh_.isLeaf(e)) continue;
        const Rgb b = source(e) + mesh_.material(e).reflectance * pushed[e];
        const Rgb delta = b - radiosity_[e];
        maxChange = std::max({maxChange, std::abs(delta.r), std::abs(delta.g), std::abs(delta.b)});
        const double largest = b.maxComponent();
        if (largest > 0)
          maxRelativeChange = std::max(maxRelativeChange, std::max({std::abs(delta.r), std::abs(delta.g), std::abs(delta.b)}) / largest);
        radiosity_[e] = b;
      }
      pull();
      ++stats_.iterations;
      stats_.unshotPowerLeft = maxChange * mesh_.scene().totalArea();
      if (maxRelativeChange <= gathering_.tolerance) break;
    }
    stats_.secondsRefine += secondsSince(t0);
  }

  /// Interior values become area-weighted averages of their children (reverse id order).
  void pull() {
    for (ElementId e = static_cast<ElementId>(mesh_.elementCount()); e-- > 0;) {
      if (mesh_.isLeaf(e)) continue;
      Rgb sum;
      const ElementId c = mesh_.firstChild(e);
      for (ElementId k = 0; k < 4; ++k) sum += radiosity_[c + k] * mesh_.area(c + k);
      radiosity_[e] = sum * (1.0 / mesh_.area(e));
    }
  }

  RadiosityMesh& mesh_;
  const SolverOptions& options_;
  const GatheringOptions& gathering_;
  const CancelToken* cancel_;
  tbb::task_arena arena_;
  InteractionSampler sampler_;
  RefinementLimits limits_;  ///< min area, max depth, element budget
  SkyLight sky_;             ///< Scene::sky's irradiance estimates
  double planeTolerance_ = 0;
  bool needsKernel_ = false;
  ErrorUnit errorUnit_ = ErrorUnit::Power;
  SolverStats stats_;
  std::vector<Rgb> radiosity_;      ///< B per element (leaves authoritative, interiors pulled)
  std::vector<GatherLink> links_;   ///< accepted links
  std::vector<Rgb> skyIrradiance_;  ///< H_sky per element; empty without a sky
  tbb::enumerable_thread_specific<KernelScratch> scratch_;
};

}  // namespace

Solution solveGathering(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                        const ProgressCallback& progress, const CancelToken* cancel, std::vector<GatherLink>* links) {
  validate(options);
  if (mesh.patchCount() > kMaxGatheringPatches)
    throw std::runtime_error("the gathering solver links every pair of input patches (P² links); this scene has " +
                             std::to_string(mesh.patchCount()) + " patches, more than its limit of " +
                             std::to_string(kMaxGatheringPatches) + ": use --solver hmc");
  if (mesh.elementCount() != mesh.patchCount())
    throw std::invalid_argument("solveGathering needs an unrefined mesh (one element per patch)");
  Gatherer gatherer(mesh, visibility, options, cancel);
  return gatherer.run(progress, links);
}

}  // namespace radmesh

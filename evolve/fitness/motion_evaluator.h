// From genome to fitness: the evaluation pipeline of one generation (sample
// the genes at the clip's frames, FK every frame, sum the weighted terms).
//
// MotionProblem holds what every evaluation shares, read-only: the skeleton,
// the base clip (baked once: DOFs that are not evolved, and environment
// channels, come from it), the base motion's local joint transforms in the
// runtime's SoA layout (core/runtime), and the fitness terms. CandidateBaker
// is one thread's workspace: its buffers are sized once, so baking a genome
// allocates nothing per frame (only one small key array per gene). A
// MotionEvaluator wraps a baker for GeneticAlgorithm.
//
// The runtime fast path (issue 14): a genome changes only the joints its
// genes move, so a bake recomputes those joints' local quaternions and keeps
// the base's for the rest, then runs core::LocalToModelJob (SoA SIMD FK) on
// the joints below a moved one (the others keep the base's matrices), and
// for the GA only on those the fitness terms read.
#pragma once

#include <memory>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/runtime/dof_pose.h"
#include "core/runtime/runtime_skeleton.h"
#include "core/runtime/soa_transform.h"
#include "core/skeleton/skeleton.h"
#include "evolve/fitness/candidate.h"
#include "evolve/fitness/fitness_term.h"
#include "evolve/ga/ga.h"

namespace kinevo::evolve {

class MotionProblem {
 public:
  // Validates the skeleton, the base clip against it and every term; bakes
  // the base clip. Errors name the clip or the term.
  static core::Expected<std::shared_ptr<const MotionProblem>> Make(core::Skeleton skeleton,
                                                                   core::Clip base,
                                                                   WeightedSum fitness);

  const core::Skeleton& skeleton() const { return skeleton_; }
  const core::Clip& base() const { return base_; }
  const core::BakedClip& base_motion() const { return base_motion_; }
  const WeightedSum& fitness() const { return fitness_; }
  const core::RuntimeSkeleton& runtime_skeleton() const { return runtime_skeleton_; }
  const core::DofPoseConverter& pose_converter() const { return pose_converter_; }
  // The base motion's local transforms: frame_count() x GroupCount() groups.
  const std::vector<core::SoaTransform>& base_locals() const { return base_locals_; }
  // The base motion's model matrices: frame_count() x JointCount(), frame-major.
  const std::vector<glm::mat4>& base_globals() const { return base_globals_; }
  // The joints the fitness terms read (WeightedSum::JointsRead) and their ancestors.
  const core::JointSubset& joints_read() const { return joints_read_; }

  // Checks that a genome's genes name distinct DOFs of the skeleton.
  core::Status CheckGenome(const Genome& genome) const;

 private:
  MotionProblem(core::Skeleton skeleton, core::Clip base, core::BakedClip base_motion,
                WeightedSum fitness, core::RuntimeSkeleton runtime_skeleton);

  core::Skeleton skeleton_;
  core::Clip base_;
  core::BakedClip base_motion_;
  WeightedSum fitness_;
  core::RuntimeSkeleton runtime_skeleton_;
  core::DofPoseConverter pose_converter_;
  std::vector<core::SoaTransform> base_locals_;
  std::vector<glm::mat4> base_globals_;
  core::JointSubset joints_read_;
};

// Which joints a CandidateBaker runs FK on.
enum class FkJoints {
  kAll,   // every joint: callers that read any joint (experiments, the UI)
  kRead,  // the problem's joints_read(); the others' Global() is unspecified
};

class CandidateBaker {
 public:
  explicit CandidateBaker(std::shared_ptr<const MotionProblem> problem,
                          FkJoints fk = FkJoints::kAll);
  // The candidate points into the baker's own buffers: not copyable or movable.
  CandidateBaker(const CandidateBaker&) = delete;
  CandidateBaker& operator=(const CandidateBaker&) = delete;

  // Bakes the genome over the base motion and runs FK on every frame. The
  // result points into this baker and stays valid until the next Bake. The
  // genome must pass problem.CheckGenome (asserted). Equal, to float
  // rounding, to core::Bake(BuildClip(base, genome)) followed by FK (on
  // the joints FkJoints names).
  const Candidate& Bake(const Genome& genome, uint64_t id);

  const MotionProblem& problem() const { return *problem_; }

 private:
  std::shared_ptr<const MotionProblem> problem_;
  core::BakedClip motion_;                   // the candidate's samples (sized like the base)
  std::vector<glm::mat4> globals_;           // frame_count * joint_count
  std::vector<float> times_;                 // the frame times, computed once
  std::vector<float> column_;                // one evolved DOF's samples, before SetChannel
  std::vector<core::SoaTransform> locals_;   // frame_count * GroupCount(), from the base
  std::vector<int> dofs_;                    // DOFs the last genome evolved, sorted
  std::vector<int> moved_;                   // joints the last genome's genes move, sorted
  std::vector<int> next_dofs_, next_moved_;  // the same for the genome being baked
  const core::JointSubset* needed_;          // joints FK must give; null: every joint
  // FK runs on the needed joints below a moved joint (and their ancestors);
  // every other entry of globals_ holds the base's matrix. The subset is
  // remade only when the moved joints change (a GA's genomes share them).
  std::vector<int> subset_moved_;  // the moved joints fk_subset_ was made for
  core::JointSubset fk_subset_;
  std::vector<int> written_;  // joints whose globals_ may differ from the base's
  bool subset_ready_ = false;
  // Gene samples by content. A GA's child copies most of its genes unchanged
  // from a parent (crossover cuts between genes, mutation touches a tenth of
  // the points), and a gene's samples depend on its DOF and control points
  // alone, so they are kept in a direct-mapped table (a slot per hash,
  // compared bit for bit on a hit): a hit gives exactly the samples a fresh
  // sampling would. Each fill gets a new id; a DOF column whose id did not
  // change since the last genome is not rewritten, and a joint none of whose
  // DOF columns changed keeps its local transforms.
  struct GeneSlot {
    uint64_t id = 0;  // 0: empty
    int dof = -1;
    std::vector<ControlPoint> points;
    std::vector<float> samples;  // frame_count values
  };
  const GeneSlot& SampleGene(const Gene& gene);
  std::vector<GeneSlot> gene_slots_;  // a power of two, bounded in floats
  uint64_t next_gene_id_ = 1;
  std::vector<uint64_t> column_id_;   // per DOF: the slot id its column holds, 0 = the base's
  std::vector<uint8_t> joint_dirty_;  // per joint: a DOF column changed this Bake
  Candidate candidate_;
};

class MotionEvaluator : public Evaluator {
 public:
  explicit MotionEvaluator(std::shared_ptr<const MotionProblem> problem)
      : baker_(std::move(problem), FkJoints::kRead) {}
  double Evaluate(const Genome& genome, uint64_t id) override {
    return baker_.problem().fitness().Evaluate(baker_.Bake(genome, id));
  }

 private:
  CandidateBaker baker_;
};

// The factory GeneticAlgorithm calls once per thread.
EvaluatorFactory MakeEvaluatorFactory(std::shared_ptr<const MotionProblem> problem);

}  // namespace kinevo::evolve

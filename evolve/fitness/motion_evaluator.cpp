#include "evolve/fitness/motion_evaluator.h"

#include <algorithm>
#include <cassert>
#include <string>

#include "evolve/genome/genome_clip.h"

namespace kinevo::evolve {

MotionProblem::MotionProblem(core::Skeleton skeleton, core::Clip base, core::BakedClip base_motion,
                             WeightedSum fitness)
    : skeleton_(std::move(skeleton)),
      base_(std::move(base)),
      base_motion_(std::move(base_motion)),
      fitness_(std::move(fitness)) {}

core::Expected<std::shared_ptr<const MotionProblem>> MotionProblem::Make(core::Skeleton skeleton,
                                                                         core::Clip base,
                                                                         WeightedSum fitness) {
  if (core::Status s = skeleton.Validate(); !s.ok()) return s;
  core::Expected<core::BakedClip> baked = core::Bake(base, skeleton);
  if (!baked.ok()) return baked.status();
  if (core::Status s = fitness.Validate(skeleton); !s.ok()) return s;
  return std::shared_ptr<const MotionProblem>(new MotionProblem(
      std::move(skeleton), std::move(base), std::move(baked).value(), std::move(fitness)));
}

core::Status MotionProblem::CheckGenome(const Genome& genome) const {
  std::vector<bool> seen(static_cast<size_t>(skeleton_.DofCount()), false);
  for (int s = 0; s < genome.GeneCount(); ++s) {
    const int dof = genome.genes[static_cast<size_t>(s)].dof;
    if (dof < 0 || dof >= skeleton_.DofCount()) {
      return core::Status::Error("genome gene " + std::to_string(s) + ": DOF index " +
                                 std::to_string(dof) + " is not a DOF of the skeleton");
    }
    if (seen[static_cast<size_t>(dof)]) {
      return core::Status::Error("genome gene " + std::to_string(s) + ": DOF '" +
                                 skeleton_.dof(dof).name + "' is evolved by two genes");
    }
    seen[static_cast<size_t>(dof)] = true;
    if (genome.genes[static_cast<size_t>(s)].points.empty()) {
      return core::Status::Error("genome gene " + std::to_string(s) + ": has no control points");
    }
  }
  return core::Status::Ok();
}

CandidateBaker::CandidateBaker(std::shared_ptr<const MotionProblem> problem)
    : problem_(std::move(problem)) {
  const core::BakedClip& base = problem_->base_motion();
  motion_ = base;
  const int frames = base.frame_count();
  const int joints = problem_->skeleton().JointCount();
  globals_.assign(static_cast<size_t>(frames) * static_cast<size_t>(joints), glm::mat4(1.0f));
  times_.resize(static_cast<size_t>(frames));
  column_.resize(static_cast<size_t>(frames));
  const double rate = problem_->base().frame_rate;
  const float duration = problem_->base().duration;
  // The same frame times as core::Bake.
  for (int f = 0; f < frames; ++f) {
    times_[static_cast<size_t>(f)] = std::min(static_cast<float>(f / rate), duration);
  }
  candidate_.skeleton = &problem_->skeleton();
  candidate_.motion = &motion_;
  candidate_.duration = duration;
  candidate_.globals = globals_;
}

const Candidate& CandidateBaker::Bake(const Genome& genome, uint64_t id) {
  assert(problem_->CheckGenome(genome).ok());
  const core::BakedClip& base = problem_->base_motion();
  const core::Skeleton& skeleton = problem_->skeleton();
  const float duration = problem_->base().duration;
  // Same shape as the base, so this copies the samples into storage that is
  // already there.
  motion_ = base;

  const int frames = motion_.frame_count();
  for (const Gene& gene : genome.genes) {
    const core::Curve curve = CurveFromGene(gene, duration);
    core::CurveCursor cursor(curve);
    for (int f = 0; f < frames; ++f) {
      column_[static_cast<size_t>(f)] = cursor.Evaluate(times_[static_cast<size_t>(f)]);
    }
    // A checked genome has finite control points, so its curve is finite.
    const core::Status s = motion_.SetChannel(gene.dof, column_);
    assert(s.ok());
    (void)s;
  }
  const size_t joints = static_cast<size_t>(skeleton.JointCount());
  for (int f = 0; f < frames; ++f) {
    skeleton.Forward(
        motion_.Pose(f),
        std::span<glm::mat4>(globals_.data() + static_cast<size_t>(f) * joints, joints));
  }
  candidate_.id = id;
  candidate_.genome = &genome;
  return candidate_;
}

EvaluatorFactory MakeEvaluatorFactory(std::shared_ptr<const MotionProblem> problem) {
  return [problem]() -> std::unique_ptr<Evaluator> {
    return std::make_unique<MotionEvaluator>(problem);
  };
}

}  // namespace kinevo::evolve

#include "evolve/fitness/motion_evaluator.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <cassert>
#include <string>

#include "core/runtime/local_to_model_job.h"
#include "evolve/genome/genome_clip.h"

namespace kinevo::evolve {

namespace {

// What core::Curve::Evaluate gives at sorted times, for a gene's curve
// (constant extrapolation, as CurveFromGene makes it): the end values
// outside the keys, else the segment that starts at or before t. It walks
// the segments once for all frames instead of searching per sample.
void SampleGeneCurve(const core::Curve& curve, std::span<const float> times, std::span<float> out) {
  const std::vector<core::Key>& keys = curve.keys();
  assert(!keys.empty() && curve.extrapolation() == core::Extrapolation::kConstant);
  const float first = keys.front().time, last = keys.back().time;
  const int segments = static_cast<int>(keys.size()) - 1;
  int s = 0;
  for (size_t f = 0; f < times.size(); ++f) {
    const float t = times[f];
    if (segments == 0 || t <= first) {
      out[f] = keys.front().value;
    } else if (t >= last) {
      out[f] = keys.back().value;
    } else {
      while (s + 1 < segments && keys[static_cast<size_t>(s + 1)].time <= t) ++s;
      out[f] = curve.EvaluateSegment(s, t);
    }
  }
}

void CopyLane(const core::SoaTransform& from, core::SoaTransform& to, int lane) {
  to.qx[lane] = from.qx[lane];
  to.qy[lane] = from.qy[lane];
  to.qz[lane] = from.qz[lane];
  to.qw[lane] = from.qw[lane];
  to.tx[lane] = from.tx[lane];
  to.ty[lane] = from.ty[lane];
  to.tz[lane] = from.tz[lane];
}

}  // namespace

MotionProblem::MotionProblem(core::Skeleton skeleton, core::Clip base, core::BakedClip base_motion,
                             WeightedSum fitness, core::RuntimeSkeleton runtime_skeleton)
    : skeleton_(std::move(skeleton)),
      base_(std::move(base)),
      base_motion_(std::move(base_motion)),
      fitness_(std::move(fitness)),
      runtime_skeleton_(std::move(runtime_skeleton)),
      pose_converter_(skeleton_) {
  const size_t groups = static_cast<size_t>(runtime_skeleton_.GroupCount());
  const int frames = base_motion_.frame_count();
  base_locals_.resize(static_cast<size_t>(frames) * groups);
  for (int f = 0; f < frames; ++f) {
    core::SoaTransform* frame = base_locals_.data() + static_cast<size_t>(f) * groups;
    // The rest pose fills the padding lanes with the identity.
    std::copy(runtime_skeleton_.RestPose().begin(), runtime_skeleton_.RestPose().end(), frame);
    for (int j = 0; j < skeleton_.JointCount(); ++j) {
      pose_converter_.ConvertJoint(j, base_motion_.Pose(f).data(), frame);
    }
  }
  base_globals_.resize(static_cast<size_t>(frames) * static_cast<size_t>(skeleton_.JointCount()));
  const size_t joints = static_cast<size_t>(skeleton_.JointCount());
  for (int f = 0; f < frames; ++f) {
    const core::LocalToModelJob job{
        &runtime_skeleton_,
        std::span<const core::SoaTransform>(base_locals_.data() + static_cast<size_t>(f) * groups,
                                            groups),
        nullptr,
        std::span<glm::mat4>(base_globals_.data() + static_cast<size_t>(f) * joints, joints)};
    const bool ran = job.Run();
    assert(ran);
    (void)ran;
  }
  // Validate() checked every term's joints, so the subset cannot fail.
  joints_read_ = core::JointSubset::Of(runtime_skeleton_, fitness_.JointsRead(skeleton_)).value();
}

core::Expected<std::shared_ptr<const MotionProblem>> MotionProblem::Make(core::Skeleton skeleton,
                                                                         core::Clip base,
                                                                         WeightedSum fitness) {
  if (core::Status s = skeleton.Validate(); !s.ok()) return s;
  core::Expected<core::BakedClip> baked = core::Bake(base, skeleton);
  if (!baked.ok()) return baked.status();
  if (core::Status s = fitness.Validate(skeleton); !s.ok()) return s;
  for (const int j : fitness.JointsRead(skeleton)) {
    if (j < 0 || j >= skeleton.JointCount()) {
      return core::Status::Error("fitness terms read joint " + std::to_string(j) +
                                 ", which the skeleton does not have");
    }
  }
  core::Expected<core::RuntimeSkeleton> runtime = core::RuntimeSkeletonBuilder::Build(skeleton);
  if (!runtime.ok()) return runtime.status();
  return std::shared_ptr<const MotionProblem>(
      new MotionProblem(std::move(skeleton), std::move(base), std::move(baked).value(),
                        std::move(fitness), std::move(runtime).value()));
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

CandidateBaker::CandidateBaker(std::shared_ptr<const MotionProblem> problem, FkJoints fk)
    : problem_(std::move(problem)),
      needed_(fk == FkJoints::kRead ? &problem_->joints_read() : nullptr) {
  locals_ = problem_->base_locals();
  const core::BakedClip& base = problem_->base_motion();
  motion_ = base;
  const int frames = base.frame_count();
  const int joints = problem_->skeleton().JointCount();
  globals_ = problem_->base_globals();
  times_.resize(static_cast<size_t>(frames));
  column_.resize(static_cast<size_t>(frames));
  const double rate = problem_->base().frame_rate;
  const float duration = problem_->base().duration;
  // The same frame times as core::Bake.
  for (int f = 0; f < frames; ++f) {
    times_[static_cast<size_t>(f)] = std::min(static_cast<float>(f / rate), duration);
  }
  // A table of about a megabyte at most, whatever the clip's length (64
  // slots at the least).
  constexpr size_t kTableFloats = size_t{1} << 20;
  size_t slots = 64;
  while (slots < 8192 && (2 * slots) * static_cast<size_t>(std::max(frames, 1)) <= kTableFloats) {
    slots *= 2;
  }
  gene_slots_.resize(slots);
  column_id_.assign(static_cast<size_t>(base.channel_count()), 0);
  joint_dirty_.assign(static_cast<size_t>(joints), 0);
  candidate_.skeleton = &problem_->skeleton();
  candidate_.motion = &motion_;
  candidate_.duration = duration;
  candidate_.globals = globals_;
}

const CandidateBaker::GeneSlot& CandidateBaker::SampleGene(const Gene& gene) {
  // FNV-1a over the DOF and the points' bits.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint32_t v) {
    for (int b = 0; b < 4; ++b) {
      h ^= (v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  mix(static_cast<uint32_t>(gene.dof));
  for (const ControlPoint& p : gene.points) {
    mix(std::bit_cast<uint32_t>(p.time));
    mix(std::bit_cast<uint32_t>(p.value));
  }
  GeneSlot& slot = gene_slots_[static_cast<size_t>(h ^ (h >> 29)) & (gene_slots_.size() - 1)];
  static_assert(sizeof(ControlPoint) == 2 * sizeof(float));
  if (slot.id != 0 && slot.dof == gene.dof && slot.points.size() == gene.points.size() &&
      std::memcmp(slot.points.data(), gene.points.data(),
                  gene.points.size() * sizeof(ControlPoint)) == 0) {
    return slot;
  }
  slot.id = next_gene_id_++;
  slot.dof = gene.dof;
  slot.points = gene.points;
  slot.samples.resize(times_.size());
  SampleGeneCurve(CurveFromGene(gene, problem_->base().duration), times_, slot.samples);
  return slot;
}

const Candidate& CandidateBaker::Bake(const Genome& genome, uint64_t id) {
  assert(problem_->CheckGenome(genome).ok());
  const core::BakedClip& base = problem_->base_motion();
  const core::Skeleton& skeleton = problem_->skeleton();
  const int frames = motion_.frame_count();
  // The samples: the DOFs the previous genome evolved and this one does not
  // go back to the base's (a GA's genomes share their DOFs, so usually
  // none), then each gene's curve is sampled on the frame grid.
  const size_t channels = static_cast<size_t>(motion_.channel_count());
  next_dofs_.clear();
  for (const Gene& gene : genome.genes) next_dofs_.push_back(gene.dof);
  std::sort(next_dofs_.begin(), next_dofs_.end());
  for (const int d : dofs_) {
    if (std::binary_search(next_dofs_.begin(), next_dofs_.end(), d)) continue;
    for (int f = 0; f < frames; ++f) column_[static_cast<size_t>(f)] = base.at(f, d);
    const core::Status s = motion_.SetChannel(d, column_);
    assert(s.ok());
    (void)s;
    column_id_[static_cast<size_t>(d)] = 0;
    joint_dirty_[static_cast<size_t>(skeleton.dof(d).joint)] = 1;
  }
  dofs_.swap(next_dofs_);
  for (const Gene& gene : genome.genes) {
    const GeneSlot& slot = SampleGene(gene);
    uint64_t& held = column_id_[static_cast<size_t>(gene.dof)];
    if (held == slot.id) continue;  // the previous genome's gene, bit for bit
    // A checked genome has finite control points, so its curve is finite.
    const core::Status s = motion_.SetChannel(gene.dof, slot.samples);
    assert(s.ok());
    (void)s;
    held = slot.id;
    joint_dirty_[static_cast<size_t>(skeleton.dof(gene.dof).joint)] = 1;
  }
  // Local transforms: the joints the previous genome moved and this one
  // does not go back to the base's; the joints this genome moves are
  // recomputed from its DOFs (every lane component is overwritten).
  const core::RuntimeSkeleton& runtime = problem_->runtime_skeleton();
  const size_t groups = static_cast<size_t>(runtime.GroupCount());
  const std::vector<core::SoaTransform>& base_locals = problem_->base_locals();
  const core::DofPoseConverter& converter = problem_->pose_converter();
  next_moved_.clear();
  for (const Gene& gene : genome.genes) next_moved_.push_back(skeleton.dof(gene.dof).joint);
  std::sort(next_moved_.begin(), next_moved_.end());
  next_moved_.erase(std::unique(next_moved_.begin(), next_moved_.end()), next_moved_.end());
  for (const int j : moved_) {
    if (std::binary_search(next_moved_.begin(), next_moved_.end(), j)) continue;
    for (int f = 0; f < frames; ++f) {
      const size_t g = static_cast<size_t>(f) * groups + static_cast<size_t>(j / 4);
      CopyLane(base_locals[g], locals_[g], j % 4);
    }
  }
  moved_.swap(next_moved_);
  for (const int j : moved_) {
    // A joint that was moved before and none of whose columns changed holds
    // these locals already; a newly moved one had base columns, so its
    // gene's column changed and it is dirty.
    if (joint_dirty_[static_cast<size_t>(j)] == 0) continue;
    converter.ConvertJointFrames(j, motion_.values().data(), channels, frames, locals_.data(),
                                 groups);
  }
  std::fill(joint_dirty_.begin(), joint_dirty_.end(), uint8_t{0});
  const size_t joints = static_cast<size_t>(skeleton.JointCount());
  if (!subset_ready_ || moved_ != subset_moved_) {
    // Entries the previous subset wrote go back to the base's matrices.
    const std::vector<glm::mat4>& base_globals = problem_->base_globals();
    for (const int j : written_) {
      for (int f = 0; f < frames; ++f) {
        const size_t k = static_cast<size_t>(f) * joints + static_cast<size_t>(j);
        globals_[k] = base_globals[k];
      }
    }
    // Below a moved joint (parents first, so one pass).
    std::vector<uint8_t> below(joints, 0);
    for (const int j : moved_) below[static_cast<size_t>(j)] = 1;
    written_.clear();
    for (size_t j = 0; j < joints; ++j) {
      const int parent = skeleton.joint(static_cast<int>(j)).parent;
      if (parent >= 0 && below[static_cast<size_t>(parent)] != 0) below[j] = 1;
      if (below[j] != 0 && (needed_ == nullptr || needed_->Contains(static_cast<int>(j)))) {
        written_.push_back(static_cast<int>(j));
      }
    }
    // Their unmoved ancestors are recomputed too, from the base's locals:
    // the same matrices the base's entries hold.
    fk_subset_ = core::JointSubset::Of(runtime, written_).value();
    subset_moved_ = moved_;
    subset_ready_ = true;
  }
  // Every frame in one job: four frames per SIMD pass.
  const core::LocalToModelJob job{&runtime, locals_, &fk_subset_, globals_, frames};
  const bool ran = job.Run();
  assert(ran);
  (void)ran;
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

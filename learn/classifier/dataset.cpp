#include "learn/classifier/dataset.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/io/retarget/retarget.h"
#include "core/base/atomic_file.h"
#include "core/project/project_io.h"
#include "learn/classifier/motion_source.h"
#include "learn/io/feature_json.h"
#include "learn/io/json_cursor.h"

namespace kinevo::learn {

std::vector<std::string> DatasetLabels(const MotionDataset& dataset) {
  if (!dataset.labels.empty()) return dataset.labels;
  std::vector<std::string> labels(kStandardLabels.begin(), kStandardLabels.end());
  auto add = [&](const std::string& label) {
    if (std::find(labels.begin(), labels.end(), label) == labels.end()) labels.push_back(label);
  };
  for (const LabelledMotion& example : dataset.examples) {
    add(example.label);
    for (const auto& [section, label] : example.section_labels) add(label);
  }
  return labels;
}

namespace {

// What reading one example needs: the dataset's directory and character,
// and the files several examples share (each project, capture and joint map
// is read once; a capture's long take is retargeted once and then cut).
struct ReadContext {
  std::string base_dir;
  const MotionDataset* dataset = nullptr;  // character, skeleton
  std::map<std::string, std::unique_ptr<core::Project>> projects;
  std::map<std::string, std::vector<NamedMotion>> captures;
  std::map<std::string, core::JointMap> maps;

  std::string Resolve(const std::string& file) const {
    std::filesystem::path path(file);
    if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
    return path.lexically_normal().string();
  }
};

core::Expected<const core::Project*> ProjectAt(const core::JsonCursor& item, ReadContext* context) {
  auto project_path = item.StringAt("project");
  if (!project_path.ok()) return project_path.status();
  const std::string key = context->Resolve(*project_path);
  auto it = context->projects.find(key);
  if (it == context->projects.end()) {
    auto project = core::LoadProject(key);
    if (!project.ok()) {
      return item.Member("project")->Error("cannot load the project: " + project.message());
    }
    it = context->projects.emplace(key, std::make_unique<core::Project>(std::move(project).value()))
             .first;
  }
  return it->second.get();
}

// The optional "start" / "end" window (seconds) of an example.
core::Status ApplyWindow(const core::JsonCursor& item, core::BakedClip* clip) {
  if (!item.Has("start") && !item.Has("end")) return core::Status::Ok();
  double start = 0.0, end = -1.0;
  if (item.Has("start")) {
    auto v = item.NumberAt("start");
    if (!v.ok()) return v.status();
    start = *v;
  }
  if (item.Has("end")) {
    auto v = item.NumberAt("end");
    if (!v.ok()) return v.status();
    end = *v;
  }
  auto window = CutWindow(*clip, start, end);
  if (!window.ok()) return item.Error(window.message());
  *clip = std::move(window).value();
  return core::Status::Ok();
}

core::Status ReadProjectExample(const core::JsonCursor& item, ReadContext* context,
                                LabelledMotion* example) {
  auto project_or = ProjectAt(item, context);
  if (!project_or.ok()) return project_or.status();
  const std::string key = context->Resolve(*item.StringAt("project"));
  auto clip_name = item.StringAt("clip");
  if (!clip_name.ok()) return clip_name.status();
  const core::Project& project = **project_or;
  const int clip_index = project.FindClip(*clip_name);
  if (clip_index < 0) {
    return item.Member("clip")->Error("project " + key + " has no clip \"" + *clip_name + "\"");
  }
  const core::Clip& clip = project.clips[clip_index];
  const core::Skeleton* skeleton = project.SkeletonFor(clip);
  if (skeleton == nullptr) {
    return item.Member("clip")->Error("clip \"" + *clip_name + "\" names character \"" +
                                      clip.character + "\", which the project does not have");
  }
  const MotionDataset& dataset = *context->dataset;
  core::Expected<core::BakedClip> baked = core::Status::Error("");
  if (dataset.character.empty() || clip.character == dataset.character) {
    if (!dataset.character.empty() && skeleton->DofCount() != dataset.skeleton.DofCount()) {
      return item.Member("clip")->Error("character \"" + clip.character + "\" of " + key + " has " +
                                        std::to_string(skeleton->DofCount()) +
                                        " DOFs, the dataset's character has " +
                                        std::to_string(dataset.skeleton.DofCount()));
    }
    baked = core::Bake(clip, *skeleton);
  } else {
    // Another character's clip (the walker's walk for a humanoid dataset):
    // retargeted by joint name like a capture.
    auto retargeted = core::RetargetClip(clip, *skeleton, dataset.skeleton, dataset.character,
                                         JointMapByName(*skeleton, dataset.skeleton));
    if (!retargeted.ok()) {
      return item.Member("clip")->Error("cannot retarget \"" + *clip_name + "\" onto " +
                                        dataset.character + ": " + retargeted.message());
    }
    baked = core::Bake(*retargeted, dataset.skeleton);
  }
  if (!baked.ok()) return item.Member("clip")->Error(baked.message());
  example->clip = std::move(baked).value();
  if (example->name.empty()) example->name = *clip_name;
  return ApplyWindow(item, &example->clip);
}

// {"bvh": FILE} or {"gltf": FILE, "clip": NAME (default: the first)},
// optional "map": a joint-map file; retargeted onto the dataset's character.
core::Status ReadCaptureExample(const core::JsonCursor& item, std::string_view kind,
                                ReadContext* context, LabelledMotion* example) {
  const MotionDataset& dataset = *context->dataset;
  auto file = item.StringAt(kind);
  if (!file.ok()) return file.status();
  if (dataset.character.empty()) {
    return item.Member(kind)->Error(
        "a capture needs the dataset's \"character\" to be retargeted onto");
  }
  const std::string path = context->Resolve(*file);
  core::JointMap map;
  if (item.Has("map")) {
    auto map_file = item.StringAt("map");
    if (!map_file.ok()) return map_file.status();
    const std::string map_path = context->Resolve(*map_file);
    auto it = context->maps.find(map_path);
    if (it == context->maps.end()) {
      auto loaded = core::LoadJointMap(map_path);
      if (!loaded.ok()) return item.Member("map")->Error(loaded.message());
      it = context->maps.emplace(map_path, std::move(loaded).value()).first;
    }
    map = it->second;
  }
  const std::string key = path + "|" + (item.Has("map") ? *item.StringAt("map") : "");
  auto it = context->captures.find(key);
  if (it == context->captures.end()) {
    auto motions = LoadCaptureMotions(path, dataset.skeleton, dataset.character, map);
    if (!motions.ok()) return item.Member(kind)->Error(motions.message());
    it = context->captures.emplace(key, std::move(motions).value()).first;
  }
  const std::vector<NamedMotion>& motions = it->second;
  const NamedMotion* chosen = &motions.front();
  if (item.Has("clip")) {
    auto clip_name = item.StringAt("clip");
    if (!clip_name.ok()) return clip_name.status();
    chosen = nullptr;
    for (const NamedMotion& m : motions) {
      if (m.name == *clip_name) chosen = &m;
    }
    if (chosen == nullptr) {
      return item.Member("clip")->Error(path + " has no animation \"" + *clip_name + "\"");
    }
  }
  example->clip = chosen->clip;
  if (example->name.empty()) example->name = chosen->name;
  return ApplyWindow(item, &example->clip);
}

// "mirror": true — the example's left/right mirror image (a left kick from
// a right one), by the character's DOF names.
core::Status MirrorExample(const core::JsonCursor& item, const MotionDataset& dataset,
                           LabelledMotion* example) {
  if (dataset.character.empty()) {
    return item.Member("mirror")->Error("mirroring needs the dataset's \"character\"");
  }
  std::vector<std::string> names;
  for (const Section& s : dataset.sections) names.push_back(s.name);
  const MirrorMap map = MirrorMapFromNames(dataset.skeleton, names);
  auto mirrored = Mirror(example->clip, map);
  if (!mirrored.ok()) return item.Member("mirror")->Error(mirrored.message());
  example->clip = std::move(mirrored).value();
  std::map<std::string, std::string> labels;
  for (const auto& [section, label] : example->section_labels) {
    std::string other = section;
    for (const auto& [a, b] : map.section_pairs) {
      if (section == a) other = b;
      if (section == b) other = a;
    }
    labels[other] = label;
  }
  example->section_labels = std::move(labels);
  example->name += "~mirror";
  return core::Status::Ok();
}

// "character": {"project": FILE, "name": NAME}.
core::Status ReadCharacter(const core::JsonCursor& root, ReadContext* context,
                           MotionDataset* dataset) {
  const core::JsonCursor item = *root.Member("character");
  if (core::Status s = item.ExpectObject(); !s.ok()) return s;
  auto project = ProjectAt(item, context);
  if (!project.ok()) return project.status();
  auto name = item.StringAt("name");
  if (!name.ok()) return name.status();
  const int c = (*project)->scene.FindCharacter(*name);
  if (c < 0) {
    return item.Member("name")->Error("the project has no character \"" + *name + "\"");
  }
  dataset->character = *name;
  dataset->character_project = context->Resolve(*item.StringAt("project"));
  dataset->skeleton = (*project)->scene.characters[static_cast<size_t>(c)].skeleton;
  return core::Status::Ok();
}

// "sections": [{"name", "dofs": [index or DOF name, ...]} or {"name",
// "joints": [joint name, ...]}]; names need the dataset's character.
core::Expected<std::vector<Section>> ReadSections(const core::JsonCursor& cursor,
                                                  const MotionDataset& dataset) {
  if (core::Status s = cursor.ExpectArray(); !s.ok()) return s;
  std::vector<Section> sections;
  const bool named = !dataset.character.empty();
  for (size_t i = 0; i < cursor.size(); ++i) {
    const core::JsonCursor item = cursor.Element(i);
    if (core::Status s = item.ExpectObject(); !s.ok()) return s;
    Section section;
    auto name = item.StringAt("name");
    if (!name.ok()) return name.status();
    if (name->empty()) return item.Member("name")->Error("the section name is empty");
    for (const Section& other : sections) {
      if (other.name == *name) {
        return item.Member("name")->Error("section \"" + *name + "\" is defined twice");
      }
    }
    section.name = *name;
    const bool by_joint = item.Has("joints");
    auto list = item.Member(by_joint ? "joints" : "dofs");
    if (!list.ok()) return list.status();
    if (core::Status s = list->ExpectArray(); !s.ok()) return s;
    if (list->size() == 0) return list->Error("a section needs at least one DOF");
    for (size_t d = 0; d < list->size(); ++d) {
      const core::JsonCursor entry = list->Element(d);
      if (!by_joint && entry.value().is_number()) {
        auto dof = entry.Integer(0, 1 << 20);
        if (!dof.ok()) return dof.status();
        section.dofs.push_back(static_cast<int>(*dof));
        continue;
      }
      auto entry_name = entry.String();
      if (!entry_name.ok()) return entry_name.status();
      if (!named) {
        return entry.Error("a DOF or joint given by name needs the dataset's \"character\"");
      }
      if (by_joint) {
        const int joint = dataset.skeleton.FindJoint(*entry_name);
        if (joint < 0) {
          return entry.Error(dataset.character + " has no joint \"" + *entry_name + "\"");
        }
        for (int dof = 0; dof < dataset.skeleton.DofCount(); ++dof) {
          if (dataset.skeleton.dof(dof).joint == joint) section.dofs.push_back(dof);
        }
      } else {
        const int dof = dataset.skeleton.FindDof(*entry_name);
        if (dof < 0) return entry.Error(dataset.character + " has no DOF \"" + *entry_name + "\"");
        section.dofs.push_back(dof);
      }
    }
    if (section.dofs.empty()) return list->Error("the joints have no DOFs");
    sections.push_back(std::move(section));
  }
  return sections;
}

core::Status ReadAugment(const core::JsonCursor& item, MotionDataset* dataset) {
  if (core::Status s = item.ExpectObject(); !s.ok()) return s;
  AugmentOptions& a = dataset->augment;
  if (item.Has("variants_per_example")) {
    auto v = item.IntegerAt("variants_per_example", 0, 1000);
    if (!v.ok()) return v.status();
    a.variants_per_example = static_cast<int>(*v);
  }
  for (auto [key, field] : {std::pair{"max_time_warp", &a.max_time_warp},
                            std::pair{"max_amplitude_change", &a.max_amplitude_change},
                            std::pair{"noise_sigma", &a.noise_sigma},
                            std::pair{"still_probability", &a.still_probability}}) {
    if (!item.Has(key)) continue;
    auto v = item.NumberAt(key);
    if (!v.ok()) return v.status();
    *field = *v;
  }
  if (item.Has("seed")) {
    auto v = item.IntegerAt("seed", 0, INT64_MAX);
    if (!v.ok()) return v.status();
    a.seed = static_cast<uint64_t>(*v);
  }
  if (item.Has("mirror")) {
    auto v = item.Member("mirror")->Bool();
    if (!v.ok()) return v.status();
    a.mirror = *v;
  }
  if (a.mirror) {
    if (dataset->character.empty()) {
      return item.Member("mirror")->Error("mirroring needs the dataset's \"character\"");
    }
    std::vector<std::string> names;
    for (const Section& s : dataset->sections) names.push_back(s.name);
    a.mirror_map = MirrorMapFromNames(dataset->skeleton, names);
  }
  if (a.still_probability > 0.0) {
    if (dataset->sections.empty()) {
      return item.Member("still_probability")
          ->Error("holding a section still needs the dataset's \"sections\"");
    }
    for (const Section& s : dataset->sections) a.still_groups.push_back(s.dofs);
  }
  if (core::Status s = a.Validate(); !s.ok()) return item.Error(s.message());
  dataset->has_augment = true;
  return core::Status::Ok();
}

core::Status ReadInlineExample(const core::JsonCursor& item, LabelledMotion* example) {
  auto frames = item.Member("frames");
  if (!frames.ok()) return frames.status();
  if (core::Status s = frames->ExpectArray(); !s.ok()) return s;
  if (frames->size() == 0) return frames->Error("expected at least one frame");
  const core::JsonCursor first = frames->Element(0);
  if (core::Status s = first.ExpectArray(); !s.ok()) return s;
  const int channels = static_cast<int>(first.size());
  if (channels == 0) return first.Error("expected at least one channel value");
  const int frame_count = static_cast<int>(frames->size());
  int dof_count = channels;
  if (item.Has("dof_count")) {
    auto dofs = item.IntegerAt("dof_count", 1, channels);
    if (!dofs.ok()) return dofs.status();
    dof_count = static_cast<int>(*dofs);
  }
  float frame_rate = 30.0f;
  if (item.Has("frame_rate")) {
    auto rate = item.NumberAt("frame_rate");
    if (!rate.ok()) return rate.status();
    if (!(*rate > 0.0)) return item.Member("frame_rate")->Error("expected a positive number");
    frame_rate = static_cast<float>(*rate);
  }
  std::vector<std::string> environment_names;
  for (int e = dof_count; e < channels; ++e) {
    environment_names.push_back("channel" + std::to_string(e));
  }
  std::vector<float> values(static_cast<size_t>(frame_count) * channels);
  for (int f = 0; f < frame_count; ++f) {
    const core::JsonCursor frame = frames->Element(static_cast<size_t>(f));
    if (core::Status s = frame.ExpectArray(); !s.ok()) return s;
    if (static_cast<int>(frame.size()) != channels) {
      return frame.Error("expected " + std::to_string(channels) + " values (as in frame 0), got " +
                         std::to_string(frame.size()));
    }
    for (int c = 0; c < channels; ++c) {
      auto v = frame.Element(static_cast<size_t>(c)).Number();
      if (!v.ok()) return v.status();
      values[static_cast<size_t>(f) * channels + c] = static_cast<float>(*v);
    }
  }
  core::Expected<core::BakedClip> clip = core::BakedClip::FromFrames(
      frame_rate, dof_count, std::move(environment_names), std::move(values));
  if (!clip.ok()) return frames->Error(clip.message());
  example->clip = std::move(clip).value();
  return core::Status::Ok();
}

}  // namespace

core::Expected<MotionDataset> DatasetFromJson(const nlohmann::json& value, std::string_view source,
                                              const std::string& base_dir) {
  const core::JsonCursor root(value, std::string(source));
  if (core::Status s = root.ExpectObject(); !s.ok()) return s;
  auto format = root.StringAt("format");
  if (!format.ok()) return format.status();
  if (*format != "kinevo-motion-dataset") {
    return root.Member("format")->Error("expected \"kinevo-motion-dataset\", got \"" + *format +
                                        "\"");
  }
  auto version = root.IntegerAt("version", 1, INT32_MAX);
  if (!version.ok()) return version.status();
  if (*version > kDatasetFormatVersion) {
    return root.Member("version")->Error(
        "the dataset was written by a newer Kinevo (format version " + std::to_string(*version) +
        "; this build reads up to " + std::to_string(kDatasetFormatVersion) + ")");
  }

  MotionDataset dataset;
  if (root.Has("labels")) {
    const core::JsonCursor labels = *root.Member("labels");
    if (core::Status s = labels.ExpectArray(); !s.ok()) return s;
    for (size_t c = 0; c < labels.size(); ++c) {
      auto label = labels.Element(c).String();
      if (!label.ok()) return label.status();
      if (label->empty()) return labels.Element(c).Error("the label is empty");
      if (std::find(dataset.labels.begin(), dataset.labels.end(), *label) != dataset.labels.end()) {
        return labels.Element(c).Error("label \"" + *label + "\" is listed twice");
      }
      dataset.labels.push_back(*label);
    }
  }
  ReadContext context;
  context.base_dir = base_dir;
  context.dataset = &dataset;
  if (root.Has("character")) {
    if (core::Status s = ReadCharacter(root, &context, &dataset); !s.ok()) return s;
  }
  if (root.Has("sections")) {
    auto sections = ReadSections(*root.Member("sections"), dataset);
    if (!sections.ok()) return sections.status();
    dataset.sections = std::move(sections).value();
  }
  if (root.Has("spectrum")) {
    auto spectrum = SpectrumOptionsFromJson(*root.Member("spectrum"));
    if (!spectrum.ok()) return spectrum.status();
    dataset.spectrum = *spectrum;
    dataset.has_spectrum = true;
  }
  if (root.Has("augment")) {
    if (core::Status s = ReadAugment(*root.Member("augment"), &dataset); !s.ok()) return s;
  }

  auto examples = root.Member("examples");
  if (!examples.ok()) return examples.status();
  if (core::Status s = examples->ExpectArray(); !s.ok()) return s;
  for (size_t i = 0; i < examples->size(); ++i) {
    const core::JsonCursor item = examples->Element(i);
    if (core::Status s = item.ExpectObject(); !s.ok()) return s;
    LabelledMotion example;
    auto label = item.StringAt("label");
    if (!label.ok()) return label.status();
    if (label->empty()) return item.Member("label")->Error("the label is empty");
    example.label = *label;
    if (item.Has("name")) {
      auto name = item.StringAt("name");
      if (!name.ok()) return name.status();
      example.name = *name;
    }
    if (item.Has("section_labels")) {
      const core::JsonCursor overrides = *item.Member("section_labels");
      if (core::Status s = overrides.ExpectObject(); !s.ok()) return s;
      for (auto it = overrides.value().begin(); it != overrides.value().end(); ++it) {
        auto section_label = overrides.StringAt(it.key());
        if (!section_label.ok()) return section_label.status();
        example.section_labels[it.key()] = *section_label;
      }
    }
    bool test = false;
    if (item.Has("split")) {
      auto split = item.StringAt("split");
      if (!split.ok()) return split.status();
      if (*split != "train" && *split != "test") {
        return item.Member("split")->Error("expected \"train\" or \"test\", got \"" + *split +
                                           "\"");
      }
      test = *split == "test";
    }
    const char* kSources[] = {"project", "bvh", "gltf", "frames"};
    std::vector<std::string> given;
    for (const char* key : kSources) {
      if (item.Has(key)) given.push_back(key);
    }
    if (given.size() != 1) {
      return item.Error(given.empty() ? "missing the motion: give \"project\" + \"clip\", \"bvh\", "
                                        "\"gltf\" or inline \"frames\""
                                      : "give one motion source (\"project\" + \"clip\", \"bvh\", "
                                        "\"gltf\" or inline \"frames\"), not \"" +
                                            given[0] + "\" and \"" + given[1] + "\"");
    }
    core::Status read = given[0] == "project" ? ReadProjectExample(item, &context, &example)
                        : given[0] == "frames"
                            ? ReadInlineExample(item, &example)
                            : ReadCaptureExample(item, given[0], &context, &example);
    if (!read.ok()) return read;
    if (item.Has("mirror")) {
      auto mirror = item.Member("mirror")->Bool();
      if (!mirror.ok()) return mirror.status();
      if (*mirror) {
        if (core::Status s = MirrorExample(item, dataset, &example); !s.ok()) return s;
      }
    }
    if (!dataset.labels.empty()) {
      auto known = [&](const std::string& l) {
        return std::find(dataset.labels.begin(), dataset.labels.end(), l) != dataset.labels.end();
      };
      if (!known(example.label)) {
        return item.Member("label")->Error("label \"" + example.label +
                                           "\" is not in the dataset's \"labels\"");
      }
      for (const auto& [section, l] : example.section_labels) {
        if (!known(l)) {
          return item.Member("section_labels")
              ->Error("label \"" + l + "\" of section \"" + section +
                      "\" is not in the dataset's \"labels\"");
        }
      }
    }
    if (!dataset.sections.empty()) {
      for (const Section& section : dataset.sections) {
        for (int dof : section.dofs) {
          if (dof >= example.clip.channel_count()) {
            return item.Error("section \"" + section.name + "\" uses DOF " + std::to_string(dof) +
                              " but this motion has " +
                              std::to_string(example.clip.channel_count()) + " channels");
          }
        }
      }
      for (const auto& [section, l] : example.section_labels) {
        bool found = false;
        for (const Section& s : dataset.sections) found |= s.name == section;
        if (!found) {
          return item.Member("section_labels")->Error("names unknown section \"" + section + "\"");
        }
      }
    }
    int variants = -1;
    if (item.Has("variants")) {
      auto v = item.IntegerAt("variants", 0, 1000);
      if (!v.ok()) return v.status();
      variants = static_cast<int>(*v);
    }
    if (test) {
      dataset.test_examples.push_back(std::move(example));
    } else {
      dataset.examples.push_back(std::move(example));
      dataset.variants.push_back(variants);
    }
  }
  return dataset;
}

core::Expected<MotionDataset> LoadDataset(const std::string& file) {
  auto text = core::ReadFile(file);
  if (!text.ok()) return text.status();
  auto json = core::ParseJson(*text, file);
  if (!json.ok()) return json.status();
  return DatasetFromJson(*json, file, std::filesystem::path(file).parent_path().string());
}

nlohmann::json DatasetToJson(const MotionDataset& dataset) {
  nlohmann::json j;
  j["format"] = "kinevo-motion-dataset";
  j["version"] = kDatasetFormatVersion;
  if (!dataset.labels.empty()) j["labels"] = dataset.labels;
  if (!dataset.character.empty()) {
    j["character"] = {{"project", dataset.character_project}, {"name", dataset.character}};
  }
  if (!dataset.sections.empty()) j["sections"] = SectionsToJson(dataset.sections);
  if (dataset.has_spectrum) j["spectrum"] = SpectrumOptionsToJson(dataset.spectrum);
  if (dataset.has_augment) {
    const AugmentOptions& a = dataset.augment;
    j["augment"] = {{"variants_per_example", a.variants_per_example},
                    {"max_time_warp", a.max_time_warp},
                    {"max_amplitude_change", a.max_amplitude_change},
                    {"noise_sigma", a.noise_sigma},
                    {"still_probability", a.still_probability},
                    {"mirror", a.mirror},
                    {"seed", a.seed}};
  }
  nlohmann::json examples = nlohmann::json::array();
  std::vector<std::pair<const LabelledMotion*, bool>> all;
  for (const LabelledMotion& example : dataset.examples) all.emplace_back(&example, false);
  size_t train_index = 0;
  for (const LabelledMotion& example : dataset.test_examples) all.emplace_back(&example, true);
  for (const auto& [pointer, test] : all) {
    const LabelledMotion& example = *pointer;
    nlohmann::json e;
    if (test) {
      e["split"] = "test";
    } else {
      if (train_index < dataset.variants.size() && dataset.variants[train_index] >= 0) {
        e["variants"] = dataset.variants[train_index];
      }
      ++train_index;
    }
    e["label"] = example.label;
    if (!example.name.empty()) e["name"] = example.name;
    if (!example.section_labels.empty()) e["section_labels"] = example.section_labels;
    e["frame_rate"] = example.clip.frame_rate();
    if (example.clip.dof_count() != example.clip.channel_count()) {
      e["dof_count"] = example.clip.dof_count();
    }
    nlohmann::json frames = nlohmann::json::array();
    for (int f = 0; f < example.clip.frame_count(); ++f) {
      nlohmann::json frame = nlohmann::json::array();
      for (float v : example.clip.Frame(f)) frame.push_back(v);
      frames.push_back(std::move(frame));
    }
    e["frames"] = std::move(frames);
    examples.push_back(std::move(e));
  }
  j["examples"] = std::move(examples);
  return j;
}

core::Expected<std::vector<LabelledMotion>> TrainingExamples(const MotionDataset& dataset) {
  std::vector<LabelledMotion> examples = dataset.examples;
  if (!dataset.has_augment) return examples;
  for (size_t k = 0; k < dataset.examples.size(); ++k) {
    AugmentOptions options = dataset.augment;
    options.seed = dataset.augment.seed + k;
    if (k < dataset.variants.size() && dataset.variants[k] >= 0) {
      options.variants_per_example = dataset.variants[k];
    }
    auto variants = Augment(std::span(&dataset.examples[k], 1), options);
    if (!variants.ok()) {
      return core::Status::Error("example " + dataset.examples[k].name + ": " + variants.message());
    }
    for (LabelledMotion& v : *variants) examples.push_back(std::move(v));
  }
  return examples;
}

core::Status SaveDataset(const MotionDataset& dataset, const std::string& file) {
  return core::WriteFileAtomic(file, DatasetToJson(dataset).dump(1) + "\n", /*keep_backup=*/true);
}

}  // namespace kinevo::learn

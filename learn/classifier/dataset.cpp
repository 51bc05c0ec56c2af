#include "learn/classifier/dataset.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/project/project_io.h"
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

// Projects referenced by several examples are loaded once.
using ProjectCache = std::map<std::string, std::unique_ptr<core::Project>>;

core::Status ReadProjectExample(const JsonCursor& item, const std::string& base_dir,
                                ProjectCache* cache, LabelledMotion* example) {
  auto project_path = item.StringAt("project");
  if (!project_path.ok()) return project_path.status();
  auto clip_name = item.StringAt("clip");
  if (!clip_name.ok()) return clip_name.status();
  std::filesystem::path path(*project_path);
  if (path.is_relative() && !base_dir.empty()) path = std::filesystem::path(base_dir) / path;
  const std::string key = path.lexically_normal().string();
  auto it = cache->find(key);
  if (it == cache->end()) {
    auto project = core::LoadProject(key);
    if (!project.ok()) {
      return item.Member("project")->Error("cannot load the project: " + project.message());
    }
    it = cache->emplace(key, std::make_unique<core::Project>(std::move(project).value())).first;
  }
  const core::Project& project = *it->second;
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
  auto baked = core::Bake(clip, *skeleton);
  if (!baked.ok()) return item.Member("clip")->Error(baked.message());
  example->clip = std::move(baked).value();
  if (example->name.empty()) example->name = *clip_name;
  return core::Status::Ok();
}

core::Status ReadInlineExample(const JsonCursor& item, LabelledMotion* example) {
  auto frames = item.Member("frames");
  if (!frames.ok()) return frames.status();
  if (core::Status s = frames->ExpectArray(); !s.ok()) return s;
  if (frames->size() == 0) return frames->Error("expected at least one frame");
  const JsonCursor first = frames->Element(0);
  if (core::Status s = first.ExpectArray(); !s.ok()) return s;
  const int channels = static_cast<int>(first.size());
  if (channels == 0) return first.Error("expected at least one channel value");
  core::BakedClip& clip = example->clip;
  clip.frame_count = static_cast<int>(frames->size());
  clip.channel_count = channels;
  clip.dof_count = channels;
  if (item.Has("dof_count")) {
    auto dofs = item.IntegerAt("dof_count", 1, channels);
    if (!dofs.ok()) return dofs.status();
    clip.dof_count = static_cast<int>(*dofs);
  }
  clip.frame_rate = 30.0f;
  if (item.Has("frame_rate")) {
    auto rate = item.NumberAt("frame_rate");
    if (!rate.ok()) return rate.status();
    if (!(*rate > 0.0)) return item.Member("frame_rate")->Error("expected a positive number");
    clip.frame_rate = static_cast<float>(*rate);
  }
  for (int e = clip.dof_count; e < channels; ++e) {
    clip.environment_names.push_back("channel" + std::to_string(e));
  }
  clip.values.resize(static_cast<size_t>(clip.frame_count) * channels);
  for (int f = 0; f < clip.frame_count; ++f) {
    const JsonCursor frame = frames->Element(static_cast<size_t>(f));
    if (core::Status s = frame.ExpectArray(); !s.ok()) return s;
    if (static_cast<int>(frame.size()) != channels) {
      return frame.Error("expected " + std::to_string(channels) + " values (as in frame 0), got " +
                         std::to_string(frame.size()));
    }
    for (int c = 0; c < channels; ++c) {
      auto v = frame.Element(static_cast<size_t>(c)).Number();
      if (!v.ok()) return v.status();
      clip.values[static_cast<size_t>(f) * channels + c] = static_cast<float>(*v);
    }
  }
  return core::Status::Ok();
}

}  // namespace

core::Expected<MotionDataset> DatasetFromJson(const nlohmann::json& value, std::string_view source,
                                              const std::string& base_dir) {
  const JsonCursor root(value, std::string(source));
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
    const JsonCursor labels = *root.Member("labels");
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
  if (root.Has("sections")) {
    auto sections = SectionsFromJson(*root.Member("sections"));
    if (!sections.ok()) return sections.status();
    dataset.sections = std::move(sections).value();
  }

  auto examples = root.Member("examples");
  if (!examples.ok()) return examples.status();
  if (core::Status s = examples->ExpectArray(); !s.ok()) return s;
  ProjectCache cache;
  for (size_t i = 0; i < examples->size(); ++i) {
    const JsonCursor item = examples->Element(i);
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
      const JsonCursor overrides = *item.Member("section_labels");
      if (core::Status s = overrides.ExpectObject(); !s.ok()) return s;
      for (auto it = overrides.value().begin(); it != overrides.value().end(); ++it) {
        auto section_label = overrides.StringAt(it.key());
        if (!section_label.ok()) return section_label.status();
        example.section_labels[it.key()] = *section_label;
      }
    }
    const bool by_reference = item.Has("project");
    const bool by_value = item.Has("frames");
    if (by_reference == by_value) {
      return item.Error(
          by_reference ? "give either \"project\" + \"clip\" or inline \"frames\", not both"
                       : "missing the motion: give \"project\" + \"clip\" or inline \"frames\"");
    }
    core::Status read = by_reference ? ReadProjectExample(item, base_dir, &cache, &example)
                                     : ReadInlineExample(item, &example);
    if (!read.ok()) return read;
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
          if (dof >= example.clip.channel_count) {
            return item.Error("section \"" + section.name + "\" uses DOF " + std::to_string(dof) +
                              " but this motion has " + std::to_string(example.clip.channel_count) +
                              " channels");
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
    dataset.examples.push_back(std::move(example));
  }
  return dataset;
}

core::Expected<MotionDataset> LoadDataset(const std::string& file) {
  auto text = core::ReadFile(file);
  if (!text.ok()) return text.status();
  auto json = ParseJson(*text, file);
  if (!json.ok()) return json.status();
  return DatasetFromJson(*json, file, std::filesystem::path(file).parent_path().string());
}

nlohmann::json DatasetToJson(const MotionDataset& dataset) {
  nlohmann::json j;
  j["format"] = "kinevo-motion-dataset";
  j["version"] = kDatasetFormatVersion;
  if (!dataset.labels.empty()) j["labels"] = dataset.labels;
  if (!dataset.sections.empty()) j["sections"] = SectionsToJson(dataset.sections);
  nlohmann::json examples = nlohmann::json::array();
  for (const LabelledMotion& example : dataset.examples) {
    nlohmann::json e;
    e["label"] = example.label;
    if (!example.name.empty()) e["name"] = example.name;
    if (!example.section_labels.empty()) e["section_labels"] = example.section_labels;
    e["frame_rate"] = example.clip.frame_rate;
    if (example.clip.dof_count != example.clip.channel_count) {
      e["dof_count"] = example.clip.dof_count;
    }
    nlohmann::json frames = nlohmann::json::array();
    for (int f = 0; f < example.clip.frame_count; ++f) {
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

core::Status SaveDataset(const MotionDataset& dataset, const std::string& file) {
  return core::WriteFileAtomic(file, DatasetToJson(dataset).dump(1) + "\n", /*keep_backup=*/true);
}

}  // namespace kinevo::learn

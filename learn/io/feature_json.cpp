#include "learn/io/feature_json.h"

#include <set>

namespace kinevo::learn {

nlohmann::json SpectrumOptionsToJson(const SpectrumOptions& options) {
  nlohmann::json j;
  j["sample_count"] = options.sample_count;
  j["bin_count"] = options.bin_count;
  if (options.first_bin != 0) j["first_bin"] = options.first_bin;
  j["real"] = options.real;
  j["imaginary"] = options.imaginary;
  j["magnitude"] = options.magnitude;
  j["normalise"] = options.normalise;
  return j;
}

core::Expected<SpectrumOptions> SpectrumOptionsFromJson(const core::JsonCursor& cursor) {
  if (core::Status s = cursor.ExpectObject(); !s.ok()) return s;
  SpectrumOptions options;
  for (auto [key, field] :
       {std::pair{"sample_count", &options.sample_count},
        std::pair{"bin_count", &options.bin_count}, std::pair{"first_bin", &options.first_bin}}) {
    if (!cursor.Has(key)) continue;
    auto v = cursor.IntegerAt(key, key == std::string_view("first_bin") ? 0 : 1, 65536);
    if (!v.ok()) return v.status();
    *field = static_cast<int>(*v);
  }
  for (auto [key, field] :
       {std::pair{"real", &options.real}, std::pair{"imaginary", &options.imaginary},
        std::pair{"magnitude", &options.magnitude}, std::pair{"normalise", &options.normalise}}) {
    if (!cursor.Has(key)) continue;
    auto v = cursor.Member(key)->Bool();
    if (!v.ok()) return v.status();
    *field = *v;
  }
  if (core::Status s = options.Validate(); !s.ok()) return cursor.Error(s.message());
  return options;
}

nlohmann::json SectionsToJson(const std::vector<Section>& sections) {
  nlohmann::json out = nlohmann::json::array();
  for (const Section& section : sections) {
    out.push_back({{"name", section.name}, {"dofs", section.dofs}});
  }
  return out;
}

core::Expected<std::vector<Section>> SectionsFromJson(const core::JsonCursor& cursor) {
  if (core::Status s = cursor.ExpectArray(); !s.ok()) return s;
  std::vector<Section> sections;
  std::set<std::string> names;
  for (size_t i = 0; i < cursor.size(); ++i) {
    const core::JsonCursor item = cursor.Element(i);
    Section section;
    auto name = item.StringAt("name");
    if (!name.ok()) return name.status();
    if (name->empty()) return item.Member("name")->Error("the section name is empty");
    if (!names.insert(*name).second) {
      return item.Member("name")->Error("section \"" + *name + "\" is defined twice");
    }
    section.name = *name;
    auto dofs = item.Member("dofs");
    if (!dofs.ok()) return dofs.status();
    if (core::Status s = dofs->ExpectArray(); !s.ok()) return s;
    if (dofs->size() == 0) return dofs->Error("a section needs at least one DOF");
    for (size_t d = 0; d < dofs->size(); ++d) {
      auto dof = dofs->Element(d).Integer(0, 1 << 20);
      if (!dof.ok()) return dof.status();
      section.dofs.push_back(static_cast<int>(*dof));
    }
    sections.push_back(std::move(section));
  }
  return sections;
}

}  // namespace kinevo::learn

#include "core/secondary/secondary_doc.h"

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"

namespace kinevo::core::secondary {

namespace {

Status ReadChain(const JsonCursor& c, SpringChain* out) {
  KINEVO_TRY(c.ExpectObject());
  KINEVO_TRY(
      c.ExpectKeys({"name", "character", "joints", "stiffness", "damping", "gravity", "mass"}));
  auto name = c.StringAt("name");
  if (!name.ok()) return name.status();
  if (name->empty() || name->size() > 64)
    return c.ErrorAt("name", "expected a name of 1 to 64 characters");
  out->name = *name;
  auto character = c.StringAt("character");
  if (!character.ok()) return character.status();
  if (character->empty()) return c.ErrorAt("character", "expected a character's name");
  out->character = *character;
  auto joints = c.Member("joints");
  if (!joints.ok()) return joints.status();
  KINEVO_TRY(joints->ExpectArray());
  if (joints->size() < 2 || joints->size() > size_t(kMaxChainLinks) + 1)
    return joints->Error("expected 2 to " + std::to_string(kMaxChainLinks + 1) + " joints, got " +
                         std::to_string(joints->size()));
  for (size_t i = 0; i < joints->size(); ++i) {
    auto j = joints->Element(i).String();
    if (!j.ok()) return j.status();
    if (j->empty()) return joints->Element(i).Error("expected a joint's name");
    out->joints.push_back(*j);
  }
  KINEVO_TRY(c.OptionalNumber("stiffness", 0.0, 10000.0, &out->stiffness));
  KINEVO_TRY(c.OptionalNumber("damping", 0.0, 1000.0, &out->damping));
  KINEVO_TRY(c.OptionalNumber("gravity", 0.0, 100.0, &out->gravity));
  KINEVO_TRY(c.OptionalNumber("mass", 0.001, 100.0, &out->mass));
  if (std::string p = ChainProblem(*out); !p.empty()) return c.ErrorAt("stiffness", p);
  return Status::Ok();
}

Status ReadRagdoll(const JsonCursor& c, RagdollSettings* out) {
  KINEVO_TRY(c.ExpectObject());
  KINEVO_TRY(
      c.ExpectKeys({"duration", "radius", "friction", "gravity", "drag", "ground", "iterations"}));
  KINEVO_TRY(c.OptionalNumber("duration", 0.1, 30.0, &out->duration));
  KINEVO_TRY(c.OptionalNumber("radius", 0.0, 1.0, &out->radius));
  KINEVO_TRY(c.OptionalNumber("friction", 0.0, 1.0, &out->friction));
  KINEVO_TRY(c.OptionalNumber("gravity", 0.0, 100.0, &out->gravity));
  KINEVO_TRY(c.OptionalNumber("drag", 0.0, 100.0, &out->drag));
  KINEVO_TRY(c.OptionalNumber("ground", -100.0, 100.0, &out->ground));
  KINEVO_TRY(c.OptionalInteger("iterations", 1, 32, &out->iterations));
  return Status::Ok();
}

}  // namespace

int SecondaryDoc::FindChain(std::string_view name) const {
  for (size_t i = 0; i < chains.size(); ++i)
    if (chains[i].name == name) return static_cast<int>(i);
  return -1;
}

Expected<SecondaryDoc> ReadSecondary(std::string_view text, std::string_view source) {
  auto json = ParseJson(text, source);
  if (!json.ok()) return json.status();
  const JsonCursor root(*json, std::string(source), "/extensions/secondary");
  KINEVO_TRY(root.ExpectObject());
  KINEVO_TRY(root.ExpectKeys({"chains", "ragdoll"}));
  SecondaryDoc doc;
  if (auto chains = root.Find("chains")) {
    KINEVO_TRY(chains->ExpectArray());
    if (chains->size() > size_t(kMaxChains))
      return chains->Error("expected at most " + std::to_string(kMaxChains) + " chains, got " +
                           std::to_string(chains->size()));
    for (size_t i = 0; i < chains->size(); ++i) {
      SpringChain chain;
      KINEVO_TRY(ReadChain(chains->Element(i), &chain));
      if (doc.FindChain(chain.name) >= 0)
        return chains->Element(i).ErrorAt(
            "name", "a chain named '" + chain.name + "' is already in the document");
      doc.chains.push_back(std::move(chain));
    }
  }
  if (auto ragdoll = root.Find("ragdoll")) KINEVO_TRY(ReadRagdoll(*ragdoll, &doc.ragdoll));
  return doc;
}

std::string WriteSecondary(const SecondaryDoc& doc) {
  nlohmann::json chains = nlohmann::json::array();
  for (const SpringChain& c : doc.chains)
    chains.push_back({{"name", c.name},
                      {"character", c.character},
                      {"joints", c.joints},
                      {"stiffness", c.stiffness},
                      {"damping", c.damping},
                      {"gravity", c.gravity},
                      {"mass", c.mass}});
  const RagdollSettings& r = doc.ragdoll;
  nlohmann::json root = {{"chains", chains},
                         {"ragdoll",
                          {{"duration", r.duration},
                           {"radius", r.radius},
                           {"friction", r.friction},
                           {"gravity", r.gravity},
                           {"drag", r.drag},
                           {"ground", r.ground},
                           {"iterations", r.iterations}}}};
  return root.dump();
}

}  // namespace kinevo::core::secondary

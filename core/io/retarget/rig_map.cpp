// Section index: name tokens (Tokenise, ClassifyName) / hierarchy (chains,
// hips, legs, chest, arms, neck) / sides / AutoMap / JSON.
#include "core/io/retarget/rig_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

namespace kinevo::core {
namespace {

enum class Part {
  kNone,
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kClavicle,
  kUpperArm,
  kForearm,
  kHand,
  kThigh,
  kShin,
  kFoot,
  kToe
};
enum Side { kNoSide = 0, kLeft = 1, kRight = 2 };

struct NameInfo {
  Part part = Part::kNone;
  int strength = 0;  // 2: the part's own word ("thigh"); 1: a weak one ("LeftHip", "Leg")
  Side side = kNoSide;
  bool helper = false;  // twist, finger, facial, end ... (skipped unless it carries the body)
  std::string words;    // the part words run together ("upperarm" for "upperarm02.L")
};

bool StartsWith(const std::string& s, std::string_view p) {
  return s.rfind(p, 0) == 0;
}
bool Contains(const std::string& s, std::string_view p) {
  return s.find(p) != std::string::npos;
}

// Lower-case tokens of a joint name, without namespace and rig prefixes:
// "mixamorig:LeftUpLeg" -> left up leg; "CC_Base_L_Thigh" -> l thigh;
// "Bip01 L Thigh" -> l thigh; "DEF-upper_arm.L.001" -> upper arm l 001.
std::vector<std::string> Tokenise(std::string_view name) {
  const size_t colon = name.find_last_of(':');
  if (colon != std::string_view::npos) name.remove_prefix(colon + 1);
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const char* const kPrefixes[] = {"mixamorig", "cc_base_", "def-",  "org-", "mch-",
                                          "j_bip_",    "bip001",   "bip01", "rl_",  "valvebiped."};
  size_t start = 0;
  for (const char* p : kPrefixes) {
    if (StartsWith(lower, p)) {
      start = std::string_view(p).size();
      break;
    }
  }
  std::vector<std::string> tokens;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) tokens.push_back(cur);
    cur.clear();
  };
  for (size_t i = start; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const unsigned char prev = static_cast<unsigned char>(name[i - 1]);
      const bool next_lower =
          i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      // camelCase ("LeftUpLeg"), acronyms before a word ("LHipJoint"), digits.
      if ((std::isupper(c) && (std::islower(prev) || (std::isupper(prev) && next_lower))) ||
          (std::isdigit(c) != 0) != (std::isdigit(prev) != 0)) {
        flush();
      }
    }
    cur += static_cast<char>(std::tolower(c));
  }
  flush();
  return tokens;
}

NameInfo ClassifyName(std::string_view name) {
  NameInfo info;
  std::vector<std::string> tokens = Tokenise(name);
  std::string joined;  // the non-side, non-digit tokens run together: "upleg", "forearm"
  int numbers = 0;
  std::set<std::string> words;
  for (std::string& t : tokens) {
    if (t == "l" || t == "left" || t == "lf" || t == "lft") {
      info.side = kLeft;
      continue;
    }
    if (t == "r" || t == "right" || t == "rt" || t == "rgt") {
      info.side = kRight;
      continue;
    }
    if (t == "c") continue;  // VRM's centre marker ("J_Bip_C_Hips")
    if (std::isdigit(static_cast<unsigned char>(t[0]))) {
      ++numbers;
      continue;
    }
    // A side glued to a part word: CMU 3ds Max's "lhand", "rhand".
    if (info.side == kNoSide && t.size() > 3 && (t[0] == 'l' || t[0] == 'r')) {
      static const char* const kGlued[] = {
          "hand",  "foot",  "hip",   "arm",    "leg",      "thigh",    "shin",    "toe",  "knee",
          "elbow", "wrist", "ankle", "collar", "shoulder", "clavicle", "forearm", "upleg"};
      const std::string rest = t.substr(1);
      for (const char* g : kGlued) {
        if (rest == g) {
          info.side = t[0] == 'l' ? kLeft : kRight;
          t = rest;
          break;
        }
      }
    }
    words.insert(t);
    joined += t;
  }
  static const char* const kHelperWords[] = {
      "twist",  "roll",   "share",      "helper",     "ik",     "pole", "target", "prop",
      "weapon", "socket", "attach",     "corrective", "jiggle", "end",  "nub",    "tip",
      "top",    "site",   "thumb",      "index",      "middle", "mid",  "ring",   "pinky",
      "little", "finger", "fingers",    "eye",        "eyes",   "jaw",  "brow",   "lip",
      "lips",   "tongue", "teeth",      "cheek",      "nose",   "ear",  "eyelid", "facial",
      "breast", "butt",   "metacarpal", "palm",       "carpal", "big",  "dummy",  "bigtoe"};
  for (const char* w : kHelperWords) {
    if (words.count(w)) info.helper = true;
  }
  if (Contains(joined, "finger") || Contains(joined, "thumb") || Contains(joined, "index") ||
      Contains(joined, "pinky") || Contains(joined, "twist") || Contains(joined, "facial") ||
      Contains(joined, "bigtoe") || Contains(joined, "tail") || Contains(joined, "hair") ||
      Contains(joined, "mouth")) {
    // Tails and hair: BCN_Epileptic's ponytail "B_PTail1..3" leaves the neck
    // and is longer than its head, so the hierarchy would take it for one.
    info.helper = true;
  }
  info.words = joined;
  auto set = [&](Part p, int strength) {
    info.part = p;
    info.strength = strength;
  };
  const std::string& s = joined;
  if (Contains(s, "thigh") || Contains(s, "upleg") || Contains(s, "upperleg") ||
      Contains(s, "femur")) {
    set(Part::kThigh, 2);
  } else if (Contains(s, "calf") || Contains(s, "shin") || Contains(s, "lowerleg") ||
             Contains(s, "loleg") || Contains(s, "knee") || Contains(s, "tibia")) {
    set(Part::kShin, 2);
  } else if (Contains(s, "toe") || Contains(s, "ball")) {
    set(Part::kToe, 2);
    // Toe digits: MakeHuman's "toe1-1.L", CC's "BigToe1", ...
    if (numbers >= 2) info.helper = true;
  } else if (Contains(s, "foot") || Contains(s, "ankle")) {
    set(Part::kFoot, 2);
  } else if (Contains(s, "forearm") || Contains(s, "lowerarm") || Contains(s, "loarm") ||
             Contains(s, "elbow")) {
    set(Part::kForearm, 2);
  } else if (Contains(s, "upperarm") || Contains(s, "uparm") || Contains(s, "humerus")) {
    set(Part::kUpperArm, 2);
  } else if (s == "arm") {
    set(Part::kUpperArm, 1);
  } else if (Contains(s, "hand") || Contains(s, "wrist")) {
    set(Part::kHand, 2);
  } else if (Contains(s, "clavicle") || Contains(s, "collar")) {
    set(Part::kClavicle, 2);
  } else if (Contains(s, "shoulder")) {
    // Mixamo's "LeftShoulder" is the clavicle, 3ds Max CMU's the upper arm,
    // MakeHuman's "shoulder01" a helper after "clavicle": a weak word.
    set(Part::kClavicle, 1);
  } else if (s == "leg") {
    set(Part::kShin, 1);  // CMU's and Mixamo's "LeftLeg"
  } else if (Contains(s, "neck")) {
    set(Part::kNeck, 2);
    info.helper = false;  // Character Creator's neck is "NeckTwist01", "NeckTwist02"
  } else if (Contains(s, "head")) {
    set(Part::kHead, 2);
  } else if (Contains(s, "hip") || Contains(s, "pelvis")) {
    // Unsided: the hips. Sided: a hip joint in the leg chain (CMU's
    // "LHipJoint", 3ds Max CMU's "LeftHip"), a weak thigh.
    if (info.side == kNoSide) {
      set(Part::kHips, 2);
    } else {
      set(Part::kThigh, 1);
    }
  } else if (Contains(s, "chest") || Contains(s, "ribs") || Contains(s, "thorax")) {
    set(Part::kChest, 2);
  } else if (Contains(s, "spine") || Contains(s, "waist") || Contains(s, "back") ||
             Contains(s, "abdomen") || Contains(s, "torso")) {
    set(Part::kSpine, 2);
  }
  return info;
}

// ---------------------------------------------------------------- hierarchy

struct Rig {
  const Skeleton& s;
  std::vector<NameInfo> names;
  std::vector<glm::vec3> pos;              // rest pose, global
  std::vector<std::vector<int>> children;  // kept children only
  std::vector<char> kept;                  // not a skipped helper
  std::vector<float> bone;                 // length of the bone from the parent
  std::vector<float> down;                 // longest kept path below the joint
  std::vector<int> leaves;                 // kept leaves in the subtree
  float size = 0.0f;

  explicit Rig(const Skeleton& skeleton) : s(skeleton) {
    const int n = s.JointCount();
    names.resize(n);
    for (int j = 0; j < n; ++j) names[j] = ClassifyName(s.joint(j).name);
    const std::vector<glm::mat4> g = s.Forward(s.DefaultPose());
    pos.resize(n);
    for (int j = 0; j < n; ++j) pos[j] = glm::vec3(g[j][3]);
    // A helper is skipped unless a joint that is not one hangs below it.
    kept.assign(n, 0);
    std::vector<char> kept_below(n, 0);
    for (int j = n - 1; j >= 0; --j) {
      kept[j] = !names[j].helper || kept_below[j];
      const int p = s.joint(j).parent;
      if (p >= 0 && kept[j]) kept_below[p] = 1;
    }
    children.assign(n, {});
    bone.assign(n, 0.0f);
    for (int j = 0; j < n; ++j) {
      const int p = s.joint(j).parent;
      if (p >= 0) bone[j] = glm::length(pos[j] - pos[p]);
      if (p >= 0 && kept[j] && kept[p]) children[p].push_back(j);
    }
    down.assign(n, 0.0f);
    leaves.assign(n, 0);
    for (int j = n - 1; j >= 0; --j) {
      if (!kept[j]) continue;
      if (children[j].empty()) leaves[j] = 1;
      for (int c : children[j]) {
        down[j] = std::max(down[j], bone[c] + down[c]);
        leaves[j] += leaves[c];
      }
    }
    size = n > 0 ? down[0] : 0.0f;
  }

  float Branch(int c) const { return bone[c] + down[c]; }
  const std::string& Name(int j) const { return s.joint(j).name; }

  std::vector<int> Major(int j, float fraction) const {
    std::vector<int> out;
    for (int c : children[j]) {
      if (Branch(c) >= fraction * size && Branch(c) > 0.0f) out.push_back(c);
    }
    return out;
  }

  // From `j` down the longest kept path to a leaf.
  std::vector<int> LongestPath(int j) const {
    std::vector<int> path = {j};
    while (!children[j].empty()) {
      int best = children[j][0];
      for (int c : children[j]) {
        if (Branch(c) > Branch(best)) best = c;
      }
      path.push_back(best);
      j = best;
    }
    return path;
  }

  bool IsAncestor(int a, int j) const {
    for (int p = s.joint(j).parent; p >= 0; p = s.joint(p).parent) {
      if (p == a) return true;
    }
    return false;
  }
};

constexpr float kMajorFraction = 0.2f;   // a leg or the spine: a fifth of the rig's longest path
constexpr float kChestFraction = 0.08f;  // an arm or the neck leaving the chest

std::string ChainText(const Rig& rig, const std::vector<int>& chain) {
  std::string out;
  for (size_t i = 0; i < chain.size() && i < 4; ++i) {
    out += (i ? " > " : "") + rig.Name(chain[i]);
  }
  if (chain.size() > 4) out += " > ...";
  return "'" + out + "'";
}

const char* const kLegRoles[4] = {"thigh", "shin", "foot", "toe"};
const char* const kArmRoles[4] = {"clavicle", "upper_arm", "forearm", "hand"};
const Part kLegParts[4] = {Part::kThigh, Part::kShin, Part::kFoot, Part::kToe};
const Part kArmParts[4] = {Part::kClavicle, Part::kUpperArm, Part::kForearm, Part::kHand};

struct LimbPick {
  int joint[4] = {-1, -1, -1, -1};
  float confidence[4] = {0, 0, 0, 0};
  std::string reason[4];
};

// Places the four parts of a limb along `chain`. Structure: the two longest
// consecutive bones start at index i*, the thigh (upper arm) is chain[i*],
// the next parts follow, the clavicle precedes. Names win where they claim
// a part (strongest word, then nearest to the structural place), as long as
// the parts stay in chain order.
LimbPick PlaceLimb(const Rig& rig, const std::vector<int>& chain, bool arm) {
  LimbPick pick;
  const int n = static_cast<int>(chain.size());
  auto len = [&](int k) { return k + 1 < n ? rig.bone[chain[k + 1]] : 0.0f; };
  // i*: the first of the two longest consecutive bones (chain[k] to chain[k + 2]).
  int best = 0;
  float best_len = -1.0f;
  for (int k = 0; k + 2 < n; ++k) {
    const float l = len(k) + len(k + 1);
    if (l > best_len) {
      best_len = l;
      best = k;
    }
  }
  if (arm && n >= 2) {
    // Arms are placed from the hand: the last joint whose bone (the forearm)
    // is long, past any finger joints nobody named. The clavicle can be
    // longer than the forearm (CMU's is), so the longest-pair rule would
    // slide the arm one joint up.
    float longest = 0.0f;
    for (int k = 1; k < n; ++k) longest = std::max(longest, rig.bone[chain[k]]);
    int hand = n - 1;
    while (hand > 1 && rig.bone[chain[hand]] < 0.35f * longest) --hand;
    best = std::max(0, hand - 2);
  }
  const int offset = arm ? 1 : 0;
  const Part* parts = arm ? kArmParts : kLegParts;
  int prev = -1;
  for (int r = 0; r < 4; ++r) {
    const int structural = best + r - offset;
    int named = -1, named_strength = 0;
    for (int k = prev + 1; k < n; ++k) {
      const NameInfo& ni = rig.names[chain[k]];
      if (ni.helper || ni.part != parts[r]) continue;
      // Equal words ("upperarm01", "upperarm02"; "upper_arm.L", "upper_arm.L.001"):
      // the first is the part, the next its second half. Different words of
      // equal strength ("LHipJoint", "LeftHip"): the one nearer the structural place.
      if (ni.strength > named_strength ||
          (ni.strength == named_strength && ni.words != rig.names[chain[named]].words &&
           std::abs(k - structural) < std::abs(named - structural))) {
        named = k;
        named_strength = ni.strength;
      }
    }
    int k = -1;
    if (named >= 0) {
      k = named;
      if (named == structural) {
        pick.confidence[r] = 1.0f;
        pick.reason[r] = "name and hierarchy";
      } else {
        pick.confidence[r] = 0.85f;
        pick.reason[r] = "name, over the bone lengths";
      }
    } else {
      // Unnamed: the structural place, or right after the previous part.
      k = prev >= 0 ? std::max(prev + 1, structural) : structural;
      if (prev >= 0 && prev + 1 < n && k != prev + 1 &&
          rig.names[chain[prev + 1]].part == Part::kNone)
        k = prev + 1;
      if (k < 0 || k >= n || k <= prev) k = -1;
      if (k >= 0) {
        const NameInfo& ni = rig.names[chain[k]];
        // A joint named for another part of a limb is not taken for this one.
        if (ni.helper || (ni.part != Part::kNone && ni.part != parts[r] &&
                          std::find(parts, parts + 4, ni.part) != parts + 4 &&
                          !(arm && r == 1 && ni.part == Part::kClavicle))) {
          k = -1;
        }
      }
      if (k >= 0) {
        pick.confidence[r] = 0.7f;
        static const char* const kArmWhy[4] = {
            "hierarchy: the joint before the upper arm", "hierarchy: two joints above the hand",
            "hierarchy: the hand's parent",
            "hierarchy: the arm's last long bone (fingers skipped)"};
        static const char* const kLegWhy[4] = {"hierarchy: the first of the two longest leg bones",
                                               "hierarchy: the second of the two longest leg bones",
                                               "hierarchy: the joint after the shin",
                                               "hierarchy: the joint after the foot"};
        pick.reason[r] = arm ? kArmWhy[r] : kLegWhy[r];
      }
    }
    if (k < 0) continue;
    // A limb part must be a joint that can move; an end joint is not.
    pick.joint[r] = chain[k];
    prev = k;
  }
  return pick;
}

Side ChainNameSide(const Rig& rig, const std::vector<int>& chain) {
  int l = 0, r = 0;
  for (int j : chain) {
    if (rig.names[j].side == kLeft) ++l;
    if (rig.names[j].side == kRight) ++r;
  }
  return l > r ? kLeft : (r > l ? kRight : kNoSide);
}

glm::vec3 SnapToAxis(const glm::vec3& v) {
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(v[a]) > std::abs(v[axis])) axis = a;
  }
  glm::vec3 out(0.0f);
  out[axis] = v[axis] >= 0.0f ? 1.0f : -1.0f;
  return out;
}

// The forward axis a rig faces when its toes do not say: the convention of
// Y-up rigs (+Z) carried to the rig's up axis (-Y for Z-up, as in Blender).
glm::vec3 DefaultForward(const glm::vec3& up) {
  if (up.y > 0.5f) return {0, 0, 1};
  if (up.y < -0.5f) return {0, 0, -1};
  if (up.z > 0.5f) return {0, -1, 0};
  if (up.z < -0.5f) return {0, 1, 0};
  return up.x > 0 ? glm::vec3(0, 0, 1) : glm::vec3(0, 0, 1);
}

}  // namespace

Expected<RigRoles> FindRigRoles(const Skeleton& skeleton) {
  if (skeleton.JointCount() == 0) return Status::Error("the skeleton has no joints");
  const Rig rig(skeleton);
  const int n = skeleton.JointCount();
  RigRoles out;
  for (int j = 0; j < n; ++j) {
    if (!rig.kept[j]) out.skipped.push_back(j);
  }
  const std::string how =
      "; give a joint map by hand (kinevo-cli import --retarget CHARACTER --map MAP.json, "
      "{\"target joint\": \"source joint\", ...}, or the Import dialog's table)";

  // Two hips: two joints named as hips, neither above the other and not
  // parted below a third one named as hips (two characters in one file, or
  // a rig we cannot tell apart). A pelvis split into a lower part that
  // carries the legs and an upper part that carries the spine, both under a
  // root pelvis (DirectX's BCN_Epileptic: B_Root_Pelvis_L -> B_LowerPelvis,
  // B_Root_Pelvis_T), is one pair of hips.
  std::vector<int> named_hips;
  for (int j = 0; j < n; ++j) {
    if (rig.kept[j] && rig.names[j].part == Part::kHips) named_hips.push_back(j);
  }
  for (size_t a = 0; a < named_hips.size(); ++a) {
    for (size_t b = a + 1; b < named_hips.size(); ++b) {
      const int ja = named_hips[a], jb = named_hips[b];
      int common = skeleton.joint(ja).parent;
      while (common >= 0 && !rig.IsAncestor(common, jb)) common = skeleton.joint(common).parent;
      // The root pelvis may carry a side-like letter ("B_Root_Pelvis_L":
      // the legs' pelvis), so its words decide, not its part.
      const bool one_pelvis = common >= 0 && (rig.names[common].part == Part::kHips ||
                                              Contains(rig.names[common].words, "pelvis"));
      if (!rig.IsAncestor(ja, jb) && !rig.IsAncestor(jb, ja) && !one_pelvis) {
        return Status::Error("two hips: '" + rig.Name(ja) + "' and '" + rig.Name(jb) +
                             "', neither above the other (two characters in one file?)" + how);
      }
    }
  }

  // The hips: the first joint from the root where two long branches part.
  int h = 0;
  while (true) {
    const std::vector<int> major = rig.Major(h, kMajorFraction);
    if (major.size() == 1) {
      h = major[0];
      continue;
    }
    if (major.empty()) {
      return Status::Error("no recognisable legs: no two long chains part below '" + rig.Name(h) +
                           "'" + how);
    }
    break;
  }
  std::vector<int> branches = rig.Major(h, kMajorFraction);
  // The spine's branch carries the arms and the head: the most leaves, then
  // a name that says spine, then the longest.
  auto spine_score = [&](int c) {
    int named = 0;
    for (int j : rig.LongestPath(c)) {
      const Part p = rig.names[j].part;
      if (p == Part::kSpine || p == Part::kChest || p == Part::kNeck || p == Part::kHead) ++named;
    }
    return std::make_tuple(rig.leaves[c], named, rig.Branch(c));
  };
  int spine_branch = branches[0];
  for (int c : branches) {
    if (spine_score(c) > spine_score(spine_branch)) spine_branch = c;
  }
  std::vector<std::vector<int>> legs;
  for (int b : branches) {
    if (b == spine_branch) continue;
    int cur = b;
    bool split = false;
    while (true) {
      const std::vector<int> major = rig.Major(cur, kMajorFraction);
      if (major.size() >= 2) {
        for (int m : major) legs.push_back(rig.LongestPath(m));
        split = true;
        break;
      }
      if (major.empty()) break;
      cur = major[0];
    }
    if (!split) legs.push_back(rig.LongestPath(b));
  }
  if (legs.size() != 2) {
    std::string found;
    for (const std::vector<int>& c : legs) found += (found.empty() ? "" : ", ") + ChainText(rig, c);
    return Status::Error("no recognisable legs: expected two leg chains leaving '" + rig.Name(h) +
                         "', found " + std::to_string(legs.size()) +
                         (found.empty() ? std::string() : " (" + found + ")") + how);
  }
  LimbPick leg_pick[2] = {PlaceLimb(rig, legs[0], false), PlaceLimb(rig, legs[1], false)};
  for (const LimbPick& p : leg_pick) {
    if (p.joint[0] < 0 || p.joint[1] < 0) {
      return Status::Error("no recognisable legs: the chains " + ChainText(rig, legs[0]) + " and " +
                           ChainText(rig, legs[1]) + " have no thigh and shin" + how);
    }
  }

  // Up: from the feet to the hips, snapped to an axis.
  auto foot_pos = [&](const LimbPick& p, const std::vector<int>& chain) {
    return rig.pos[p.joint[2] >= 0 ? p.joint[2] : chain.back()];
  };
  const glm::vec3 feet = 0.5f * (foot_pos(leg_pick[0], legs[0]) + foot_pos(leg_pick[1], legs[1]));
  out.up =
      glm::length(rig.pos[h] - feet) > 1e-6f ? SnapToAxis(rig.pos[h] - feet) : glm::vec3(0, 1, 0);

  // The hips role: the split, or the nearest joint above it named as hips
  // (3ds Max Biped's thighs may leave "Bip01 Spine" below "Bip01 Pelvis").
  out.hips = h;
  float hips_conf = rig.names[h].part == Part::kHips ? 1.0f : 0.8f;
  std::string hips_reason =
      rig.names[h].part == Part::kHips ? "name and hierarchy" : "hierarchy: where the legs part";
  if (rig.names[h].part != Part::kHips) {
    for (int p = skeleton.joint(h).parent; p >= 0; p = skeleton.joint(p).parent) {
      if (rig.names[p].part == Part::kHips) {
        out.hips = p;
        hips_conf = 0.9f;
        hips_reason = "name (the legs part at '" + rig.Name(h) + "')";
        break;
      }
    }
  }

  // The chest: along the spine, the first joint where three branches
  // (two arms and the neck) leave.
  std::vector<int> spine_path;
  int chest = -1;
  {
    int cur = spine_branch, two_way = -1;
    std::vector<int> two_way_path;
    while (true) {
      const std::vector<int> major = rig.Major(cur, kChestFraction);
      if (major.size() >= 3) {
        chest = cur;
        break;
      }
      if (major.size() == 2 && two_way < 0) {
        two_way = cur;
        two_way_path = spine_path;
      }
      if (major.empty()) {
        // No three-way split: a rig with arms and no neck (Kinevo's walker)
        // has its arms at the first two-way split.
        if (two_way >= 0) {
          chest = two_way;
          spine_path = two_way_path;
        }
        break;
      }
      spine_path.push_back(cur);
      int next = major[0];
      for (int m : major) {
        if (rig.leaves[m] > rig.leaves[next]) next = m;
      }
      cur = next;
    }
  }
  std::vector<std::vector<int>> arms;
  std::vector<int> neck_chain;
  if (chest >= 0) {
    out.chest = chest;
    out.spine = spine_path;
    // 3ds Max Biped hangs the clavicles from "Bip01 Neck": a split named
    // neck is the neck, and the chest is the spine joint below it.
    if (rig.names[chest].part == Part::kNeck && !out.spine.empty()) {
      out.chest = out.spine.back();
      out.spine.pop_back();
    }
    std::vector<int> b = rig.Major(chest, kChestFraction);
    // The arms: the pair of branches most alike in length (the longer pair
    // on a tie, so breasts do not pass for arms); the neck: what is left,
    // the branch with a head-named joint first, else the longest.
    int a0 = -1, a1 = -1;
    float best = 1e30f;
    for (size_t i = 0; i < b.size(); ++i) {
      for (size_t k = i + 1; k < b.size(); ++k) {
        const float li = rig.Branch(b[i]), lk = rig.Branch(b[k]);
        const float diff = std::abs(li - lk) / std::max(li, lk);
        const float score = diff - 0.01f * std::min(li, lk) / std::max(rig.size, 1e-6f);
        const Side si = ChainNameSide(rig, rig.LongestPath(b[i]));
        const Side sk = ChainNameSide(rig, rig.LongestPath(b[k]));
        const float named_pair = (si != kNoSide && sk != kNoSide && si != sk) ? -1.0f : 0.0f;
        if (score + named_pair < best) {
          best = score + named_pair;
          a0 = b[i];
          a1 = b[k];
        }
      }
    }
    arms = {rig.LongestPath(a0), rig.LongestPath(a1)};
    auto has_head = [&](int c) {
      for (int j : rig.LongestPath(c)) {
        if (rig.names[j].part == Part::kHead) return true;
      }
      return false;
    };
    int neck_branch = -1;
    for (int c : b) {
      if (c == a0 || c == a1) continue;
      if (neck_branch < 0 || std::make_pair(has_head(c), rig.Branch(c)) >
                                 std::make_pair(has_head(neck_branch), rig.Branch(neck_branch))) {
        neck_branch = c;
      }
    }
    if (neck_branch >= 0) {
      neck_chain = rig.LongestPath(neck_branch);
      int head = -1;
      for (int j : neck_chain) {
        if (rig.names[j].part == Part::kHead && !rig.names[j].helper) {
          head = j;
          break;
        }
      }
      if (head < 0) head = neck_chain.back();
      out.head = head;
      if (out.chest != chest) out.neck.push_back(chest);
      for (int j : neck_chain) {
        if (j == head) break;
        out.neck.push_back(j);
      }
    }
  } else {
    // No arms: the spine runs to its end; its last joint is the head.
    const std::vector<int> path = rig.LongestPath(spine_branch);
    for (size_t i = 0; i + 1 < path.size(); ++i) out.spine.push_back(path[i]);
    if (!path.empty() && path.size() > 1) out.head = path.back();
  }

  // Sides: by the names when both legs say opposite sides, else by the rest
  // pose (left = up x forward; forward from the heels to the toes).
  const Side s0 = ChainNameSide(rig, legs[0]), s1 = ChainNameSide(rig, legs[1]);
  glm::vec3 forward(0.0f);
  for (const LimbPick& p : leg_pick) {
    if (p.joint[2] >= 0 && p.joint[3] >= 0) forward += rig.pos[p.joint[3]] - rig.pos[p.joint[2]];
  }
  forward -= glm::dot(forward, out.up) * out.up;
  if (glm::length(forward) < 1e-6f) forward = DefaultForward(out.up);
  const glm::vec3 left = glm::normalize(glm::cross(out.up, glm::normalize(forward)));
  bool swap_legs;
  float side_factor = 1.0f;
  std::string side_note;
  if (s0 != kNoSide && s1 != kNoSide && s0 != s1) {
    out.sides_from_names = true;
    swap_legs = s0 == kRight;
  } else {
    swap_legs = glm::dot(rig.pos[leg_pick[0].joint[0]] - rig.pos[h], left) <
                glm::dot(rig.pos[leg_pick[1].joint[0]] - rig.pos[h], left);
    side_factor = 0.9f;
    side_note = ", side from the rest pose";
  }
  if (swap_legs) {
    std::swap(legs[0], legs[1]);
    std::swap(leg_pick[0], leg_pick[1]);
  }
  LimbPick arm_pick[2];
  if (arms.size() == 2) {
    arm_pick[0] = PlaceLimb(rig, arms[0], true);
    arm_pick[1] = PlaceLimb(rig, arms[1], true);
    const Side a0 = ChainNameSide(rig, arms[0]), a1 = ChainNameSide(rig, arms[1]);
    bool swap_arms;
    if (a0 != kNoSide && a1 != kNoSide && a0 != a1) {
      swap_arms = a0 == kRight;
    } else {
      auto far = [&](const LimbPick& p, const std::vector<int>& c) {
        return rig.pos[p.joint[1] >= 0 ? p.joint[1] : c.back()];
      };
      swap_arms =
          glm::dot(far(arm_pick[0], arms[0]), left) < glm::dot(far(arm_pick[1], arms[1]), left);
    }
    if (swap_arms) std::swap(arm_pick[0], arm_pick[1]);
  }

  // Roles, in the documented order.
  auto add = [&](std::string role, int joint, float conf, std::string reason) {
    if (joint >= 0) out.roles.push_back({std::move(role), joint, conf, std::move(reason)});
  };
  auto trunk = [&](int j, Part part) {
    const bool named = rig.names[j].part == part;
    return std::make_pair(named ? 1.0f : 0.8f,
                          std::string(named ? "name and hierarchy" : "hierarchy"));
  };
  add("hips", out.hips, hips_conf, hips_reason);
  for (size_t i = 0; i < out.spine.size(); ++i) {
    const auto [c, r] = trunk(out.spine[i], Part::kSpine);
    add("spine." + std::to_string(i), out.spine[i], c,
        r + (r == "hierarchy" ? ": between the hips and the chest" : ""));
  }
  if (out.chest >= 0) {
    const bool named =
        rig.names[out.chest].part == Part::kChest || rig.names[out.chest].part == Part::kSpine;
    add("chest", out.chest, named ? 1.0f : 0.8f,
        named ? "name and hierarchy" : "hierarchy: where the arms and the neck leave");
  }
  for (size_t i = 0; i < out.neck.size(); ++i) {
    const auto [c, r] = trunk(out.neck[i], Part::kNeck);
    add("neck." + std::to_string(i), out.neck[i], c,
        r + (r == "hierarchy" ? ": between the chest and the head" : ""));
  }
  if (out.head >= 0) {
    const auto [c, r] = trunk(out.head, Part::kHead);
    add("head", out.head, c, r + (r == "hierarchy" ? ": the end of the neck" : ""));
  }
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "l_" : "r_";
    if (arms.size() == 2) {
      for (int r = 0; r < 4; ++r) {
        add(p + kArmRoles[r], arm_pick[side].joint[r], arm_pick[side].confidence[r] * side_factor,
            arm_pick[side].reason[r] + side_note);
      }
    }
    for (int r = 0; r < 4; ++r) {
      add(p + kLegRoles[r], leg_pick[side].joint[r], leg_pick[side].confidence[r] * side_factor,
          leg_pick[side].reason[r] + side_note);
    }
  }
  return out;
}

JointMap AutoJointMap::ToJointMap() const {
  JointMap map;
  for (const JointMapEntry& e : entries) map[e.target] = e.source;
  return map;
}

Expected<AutoJointMap> AutoMap(const Skeleton& source, const Skeleton& target) {
  Expected<RigRoles> s = FindRigRoles(source);
  if (!s) return Status::Error("the source skeleton: " + s.message());
  Expected<RigRoles> t = FindRigRoles(target);
  if (!t) return Status::Error("the target skeleton: " + t.message());
  AutoJointMap out;
  out.source_up = s->up;

  // target joint -> (source joint, confidence, reason)
  std::map<int, JointMapEntry> by_target;
  auto pair = [&](const RigRole* tr, const RigRole* sr) {
    if (tr == nullptr || sr == nullptr) return;
    if (target.joint(tr->joint).rotation_dof[0] < 0 &&
        target.joint(tr->joint).rotation_dof[1] < 0 &&
        target.joint(tr->joint).rotation_dof[2] < 0 && tr->joint != t->hips) {
      return;  // nothing to drive
    }
    by_target[tr->joint] = {target.joint(tr->joint).name, source.joint(sr->joint).name,
                            std::min(tr->confidence, sr->confidence), sr->reason};
  };
  for (const RigRole& tr : t->roles) {
    if (tr.role.rfind("spine.", 0) == 0 || tr.role.rfind("neck.", 0) == 0) continue;
    pair(&tr, s->Find(tr.role));
  }
  // Chains end to end: first with first, the rest spread evenly.
  auto chain = [&](const std::string& prefix, size_t tn, size_t sn) {
    for (size_t i = 0; i < tn && sn > 0; ++i) {
      const size_t k =
          tn == 1 ? 0
                  : static_cast<size_t>(std::lround(static_cast<double>(i) * (sn - 1) / (tn - 1)));
      pair(t->Find(prefix + std::to_string(i)), s->Find(prefix + std::to_string(k)));
    }
  };
  chain("spine.", t->spine.size(), s->spine.size());
  chain("neck.", t->neck.size(), s->neck.size());
  if (by_target.empty()) {
    return Status::Error("the source and target share no joint role; give a joint map by hand");
  }

  std::set<int> used_source;
  int with_role = 0;
  std::set<int> target_roles;
  for (const RigRole& tr : t->roles) target_roles.insert(tr.joint);
  float sum = 0.0f;
  for (int j = 0; j < target.JointCount(); ++j) {
    const Joint& joint = target.joint(j);
    const bool drivable =
        joint.rotation_dof[0] >= 0 || joint.rotation_dof[1] >= 0 || joint.rotation_dof[2] >= 0;
    auto it = by_target.find(j);
    if (it != by_target.end()) {
      out.entries.push_back(it->second);
      used_source.insert(source.FindJoint(it->second.source));
      sum += it->second.confidence;
    } else if (drivable) {
      out.unmapped_target.push_back(joint.name);
    }
    if (drivable && target_roles.count(j)) ++with_role;
  }
  out.confidence = with_role > 0 ? sum / static_cast<float>(with_role) : 0.0f;
  std::set<int> skipped(s->skipped.begin(), s->skipped.end());
  for (int j = 0; j < source.JointCount(); ++j) {
    const Joint& joint = source.joint(j);
    const bool has_dofs = joint.rotation_dof[0] >= 0 || joint.rotation_dof[1] >= 0 ||
                          joint.rotation_dof[2] >= 0 || joint.translation_dof[0] >= 0;
    if (skipped.count(j)) {
      out.skipped_source.push_back(joint.name);
    } else if (has_dofs && !used_source.count(j)) {
      out.unmapped_source.push_back(joint.name);
    }
  }
  return out;
}

std::string JointMapToJson(const JointMap& map) {
  nlohmann::ordered_json doc = nlohmann::ordered_json::object();
  for (const auto& [t, s] : map) doc[t] = s;
  return doc.dump(2) + "\n";
}

}  // namespace kinevo::core

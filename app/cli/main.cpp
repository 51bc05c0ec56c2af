// kinevo-cli: the headless command line. Everything the editor does is meant
// to be reachable from here (DESIGN §1.6).
//
// Each subcommand is one function that takes the arguments after its name and
// returns the process exit code (0 success, 1 failure, with the reason on
// stderr). kSubcommands lists them; `kinevo-cli --help` prints the list and
// `kinevo-cli help COMMAND` one command's usage. To add a subcommand (export,
// evolve, train, render, ...), write its function — in its own file under
// app/cli/ once it grows, added to app/CMakeLists.txt — and add a row.
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "app/cli/direct_command.h"
#include "app/cli/evolve_command.h"
#include "app/cli/evolve_experiments_command.h"
#include "app/cli/io_commands.h"
#include "app/cli/metrics_command.h"
#include "app/cli/mogen_command.h"
#ifdef KINEVO_HAVE_UI
#include "app/cli/render_command.h"
#endif
#include "app/cli/train_command.h"
#include "core/base/subprocess.h"
#include "core/io/motion_file.h"
#include "core/project/project_io.h"

namespace {

using kinevo::core::ChannelKind;
using kinevo::core::Clip;
using kinevo::core::Expected;
using kinevo::core::Project;

using Args = std::span<const std::string_view>;

struct Subcommand {
  std::string_view name;
  std::string_view arguments;  // the usage line after the name
  std::string_view summary;    // one line for the command list
  std::string_view details;    // the rest of `help COMMAND`
  int (*run)(Args args);
};

int RunInfo(Args args);
int RunHelp(Args args);

constexpr Subcommand kSubcommands[] = {
    {"info", "PROJECT", "load a project and print what it holds",
     "Loads PROJECT (a .kinevo file), checks it, and prints its characters\n"
     "(joints, DOFs), clips (duration, frame rate, frames, channels, keys),\n"
     "props, cameras and timeline tracks. Exits 1 with the reason if the file\n"
     "cannot be loaded.",
     RunInfo},
    {"evolve", "PROJECT (--config FILE [--session] | --resume) [--generations N] -o OUT",
     "evolve motions with the genetic algorithm",
     "Runs the genetic algorithm described by the JSON config FILE (character,\n"
     "base clip, example clips and their interesting DOFs, population, GA\n"
     "variant, selection, rates, seed, weighted fitness terms, including a\n"
     "classifier constraint with a learn/ model file; see\n"
     "docs/EVOLUTION.md) on PROJECT, prints generation, best and mean fitness\n"
     "per generation, and writes OUT: PROJECT plus the best candidates as\n"
     "keyed clips evolved_1, evolved_2, ... With --session OUT also holds the\n"
     "evolution session (every generation, docs/SESSION.md), which the editor's\n"
     "Evolve panel opens where the run ended; --resume continues the session\n"
     "saved in PROJECT for N (default: the config's) more generations.",
     kinevo::app::RunEvolveCommand},
    {"evolve-experiments", "[--out FILE] [OPTIONS]", "rerun the paper's two evolution experiments",
     "Kicks at a raised box and a walk past a box on the floor, on the demo's\n"
     "walker and humanoid, over N seeds (default 20, population 30, 30\n"
     "generations), each without and with the classifier constraint (\"must be\n"
     "a kick\" / \"must be a walk\", a classifier per character trained here\n"
     "from DATASET); then a simulated user who ranks the kick's candidates by\n"
     "the highest toe (ranking-only evolution, all or a grid of them). Writes\n"
     "success, recognition and generations needed as Markdown (default\n"
     "docs/EVOLUTION_RESULTS.md). Options: --seeds N, --population N,\n"
     "--generations N, --threads N, --project PROJECT (default\n"
     "assets/demo/demo.kinevo), --dataset DATASET (default\n"
     "tests/data/learn/standard_motions.json), --classifier-seed N,\n"
     "--classifier-weight W (default 1), --user-rise METRES (default 0.25),\n"
     "--grid N (default 12), --kick-constraint-on whole|leg (default whole:\n"
     "the whole motion must be a kick; leg: the kicking leg's section),\n"
     "--kick-box-rise METRES (default 0.20), --showcase DIR (writes\n"
     "DIR/kick.kinevo, DIR/kick_punch_arms.kinevo and DIR/walk.kinevo: the\n"
     "boxes as props, the best candidates of seed N (--showcase-seed N,\n"
     "default 1) with the constraint off and on as clips, side cameras, to\n"
     "render or open). Also runs the kick with the arms free to take a punch's.",
     kinevo::app::RunEvolveExperimentsCommand},
    {"export", "PROJECT (--clip NAME ... | --all | --timeline) -o FILE.glb|FILE.gltf",
     "export clips to glTF 2.0",
     "Writes the clips' characters as a skinned figure and one glTF animation per\n"
     "clip. Curves glTF cannot express exactly are resampled at the clip's rate and\n"
     "reduced within a tolerance. Options:\n"
     "  --tolerance-deg X   largest rotation error (default 0.1)\n"
     "  --tolerance-mm Y    largest translation error (default 0.1)\n"
     "  --timeline          the timeline as one animation over its characters\n"
     "  --bake              a key at every frame instead of the reduced keys\n"
     "  --embed             .gltf only: embed the buffer instead of FILE.bin\n"
     "  --no-mesh           nodes, skin and animations only",
     kinevo::app::RunExportCommand},
    {"import",
     "FILE [--into PROJECT] [--retarget CHARACTER [--map MAP.json] [--write-map MAP.json]] "
     "[--reduce TOL] [--no-foot-lock] -o OUT.kinevo",
     "import glTF / GLB, BVH, FBX, Collada or DirectX characters and animations",
     "Adds the file's characters and clips to PROJECT (or to a new project) and\n"
     "saves the result to OUT. With --retarget, the clips are retargeted onto the\n"
     "project's CHARACTER instead of adding the source skeleton, by the automatic\n"
     "joint map (names of any common rig convention, the hierarchy and the rest\n"
     "pose; docs/RETARGETING.md), which is printed with its confidences. MAP.json\n"
     "({\"target joint\": \"source joint\"}) overrides any entry; --write-map saves\n"
     "the map in use for editing. A retargeted clip's feet are planted while they\n"
     "stand (within 3 cm of their lowest height, under 0.5 m/s) by the leg IK,\n"
     "blended over 0.1 s; --no-foot-lock keeps them as retargeted. --reduce TOL\n"
     "drops the keys of the capture that linear interpolation restores within\n"
     "TOL (degrees for rotations,\n"
     "millimetres for translations) and prints how many keys remain.",
     kinevo::app::RunImportCommand},
    {"metrics", "PROJECT [--clip NAME] [--channels] [--json] | --table",
     "measure clips by the procedural-animation thesis's D, R, C, P and Feel",
     "Prints, for every clip of PROJECT (or only --clip NAME), the thesis's\n"
     "measures (docs/PROCEDURAL.md): Deviation D (0..1, against the linear motion\n"
     "between the same keys), Repetition R (autocorrelation period in seconds and\n"
     "strength 0..1), Control C (numbers that steer it: keys, handles, easings,\n"
     "modifier parameters), Performance P (measured nanoseconds to sample a\n"
     "frame) and the animator's Feel rating. --channels adds a line per channel;\n"
     "--json prints JSON instead. --table prints docs/PROCEDURAL.md's reference\n"
     "table (easing families, keyframes, each modifier) as Markdown.",
     kinevo::app::RunMetricsCommand},
#ifdef KINEVO_HAVE_UI
    {"render", "PROJECT --clip NAME --frames A-B -o out/frame_####.png|.exr",
     "render a clip to PNG or EXR frames, headless",
     "Draws frames A to B (inclusive; default the whole clip) of the clip with the\n"
     "editor's Vulkan renderer offscreen (no window or display; lavapipe works) and\n"
     "writes one image per frame: #### becomes the zero-padded frame number, .png\n"
     "writes 8-bit sRGB, .exr half-float linear RGB. Missing directories are created.\n"
     "Options:\n"
     "  --size WxH       image size (default 1280x720)\n"
     "  --camera NAME    a scene camera; default: an automatic camera framing the\n"
     "                   clip's character over the whole frame range\n"
     "See docs/RENDERING.md.",
     kinevo::app::RunRenderCommand},
#endif
    {"train", "DATASET -o MODEL | PROJECT.kinevo --character C [-o MODEL] [--save-in-project OUT]",
     "train the motion classifier on a labelled dataset or a project's labelled clips",
     "Loads the labelled dataset (docs/LEARNING.md §5), adds its augmented variants,\n"
     "trains one network per section and the whole-motion network, printing the MSE\n"
     "of every epoch, prints the held-out confusion matrix of its \"split\": \"test\"\n"
     "examples and writes MODEL.\n"
     "With PROJECT.kinevo, trains on the labelled clips of character C exactly as the\n"
     "editor's Learn panel does (same model for the same project and seed), writes\n"
     "MODEL and/or OUT.kinevo, the project with the model saved in it. Project options:\n"
     "  --character C         the character whose labelled clips train it (required)\n"
     "  --clip NAME           only these clips (repeatable; each must have a label)\n"
     "  --incremental         continue from the project's model (warm start, 20 epochs)\n"
     "  --save-in-project OUT write the project with the model as its \"classifier\"\n"
     "Options:\n"
     "  --algorithm lm|gd     Levenberg-Marquardt (default) or gradient descent + momentum\n"
     "  --hidden N            hidden units of each section network (default 8)\n"
     "  --motion-hidden N     hidden units of the whole-motion network (default 8)\n"
     "  --epochs N            at most N epochs per network (default 100)\n"
     "  --validation F        early-stopping split, a fraction in [0, 1) (default 0.2)\n"
     "  --seed N              initialisation and split seed (default 1)\n"
     "  --attempts N          fresh starts per network, the best kept (default 3)\n"
     "  --threads N           networks trained at once (default 0: one per core; the\n"
     "                        model is the same for every N)\n"
     "  --learning-rate X, --momentum M   gradient descent settings\n"
     "  --features real|imaginary|magnitude[+...]   spectrum parts (default real)\n"
     "  --samples N, --bins K  resampled length (default 64), bins kept (default 8)\n"
     "  --no-augment          ignore the dataset's \"augment\" settings\n"
     "  --quiet               no per-epoch rows",
     kinevo::app::RunTrainCommand},
    {"classify", "MODEL CLIP... [--character PROJECT:NAME] [--start S] [--end S] [--segments]",
     "recognise motions with a trained classifier",
     "Prints each CLIP's whole-motion label and the probability of every label, then\n"
     "each section's. --segments labels a long capture over time instead: windows of\n"
     "--window S seconds (default 2) every --hop S (default 0.25), merged into ranges\n"
     "(\"0.00-3.20 s walk (0.91)\"; ranges under --min-segment S, default 0.5, join a\n"
     "neighbour). CLIP is a BVH, glTF, FBX or Collada file (retargeted onto the model's\n"
     "character by the default joint map, or --map MAP.json), PROJECT.kinevo:CLIP,\n"
     "or PROJECT.kinevo (all its clips). --start / --end cut a window (seconds).\n"
     "--character PROJECT:NAME gives the skeleton when the model's is not bundled.",
     kinevo::app::RunClassifyCommand},
    {"mogen", "train|complete|eval ...", "train, run and measure the MoGen motion generator",
     "train: learns from each CAPTURE (BVH / glTF retargeted onto the bundled humanoid or\n"
     "  --character PROJECT:NAME, or PROJECT.kinevo:CLIP) with every DOF driven; writes\n"
     "  MEMORY (JSON). --rule copy|velocity|blend, --paper (the paper's rules as written).\n"
     "complete: drives the DOFS of --control (joints or DOFs, comma-separated) from the\n"
     "  clip and lets the memory complete the rest; writes OUT: the project plus the\n"
     "  clip \"CLIP mogen\". --rule overrides the memory's step rule.\n"
     "eval: the accuracy table of docs/MOGEN.md on the CAPTUREs (default\n"
     "  tests/data/bvh/cmu/*.bvh): learn 70 %, drive the hips (and the right arm),\n"
     "  complete the rest; every completer (--completers a,b; a generator's settings may\n"
     "  follow, \"mogen-copy:maxlen=12\"). --ahead N: predict N steps ahead (default 15,\n"
     "  0: none). -o FILE writes the table.",
     kinevo::app::RunMogenCommand},
    {"direct", "PROJECT -o OUT.kinevo [--fps N] [--horizon S]",
     "solve the directed characters' paths (motion fusion)",
     "Reads the paths, props and handshakes of PROJECT's \"direct\" extension\n"
     "(docs/DIRECTING.md), lets each character's mode table choose its motion\n"
     "modes, predicts and avoids collisions, queues exclusive resources, fits\n"
     "each character's walk cycle to its path with its feet planted by IK, and\n"
     "writes OUT: PROJECT with one clip per character (direct_NAME) on its\n"
     "timeline track. Prints per character the modes chosen, the collisions\n"
     "found and avoided, and the foot slide during stance. --fps: frames per\n"
     "second of the clips (default 30); --horizon: seconds collisions are\n"
     "predicted ahead (default 3).",
     kinevo::app::RunDirectCommand},
    {"help", "[COMMAND]", "list the commands, or explain one", "", RunHelp},
};

const Subcommand* FindSubcommand(std::string_view name) {
  for (const Subcommand& c : kSubcommands) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

void PrintUsage(std::FILE* to) {
  std::fprintf(to,
               "usage: kinevo-cli COMMAND [ARGUMENTS]\n"
               "\n"
               "Kinevo's headless command line. Commands:\n");
  for (const Subcommand& c : kSubcommands) {
    const std::string head = std::string(c.name) + " " + std::string(c.arguments);
    std::fprintf(to, "  %-20s %.*s\n", head.c_str(), static_cast<int>(c.summary.size()),
                 c.summary.data());
  }
  std::fprintf(to,
               "\n"
               "Run 'kinevo-cli help COMMAND' for one command's details.\n");
}

void PrintCommandUsage(const Subcommand& c, std::FILE* to) {
  std::fprintf(to, "usage: kinevo-cli %.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
               static_cast<int>(c.arguments.size()), c.arguments.data());
  std::fprintf(to, "\n%.*s\n", static_cast<int>(c.summary.size()), c.summary.data());
  if (!c.details.empty()) {
    std::fprintf(to, "\n%.*s\n", static_cast<int>(c.details.size()), c.details.data());
  }
}

bool IsHelpFlag(std::string_view a) {
  return a == "--help" || a == "-h";
}

// A usage error: the message, then how to get help; exit code 1.
int UsageError(const Subcommand& c, const std::string& message) {
  std::fprintf(stderr, "kinevo-cli %.*s: %s\n", static_cast<int>(c.name.size()), c.name.data(),
               message.c_str());
  std::fprintf(stderr, "usage: kinevo-cli %.*s %.*s (see 'kinevo-cli help %.*s')\n",
               static_cast<int>(c.name.size()), c.name.data(), static_cast<int>(c.arguments.size()),
               c.arguments.data(), static_cast<int>(c.name.size()), c.name.data());
  return 1;
}

// ---------------------------------------------------------------------------
// help

int RunHelp(Args args) {
  if (args.empty()) {
    PrintUsage(stdout);
    return 0;
  }
  const Subcommand* c = FindSubcommand(args[0]);
  if (c == nullptr) {
    std::fprintf(stderr, "kinevo-cli help: unknown command '%.*s'\n",
                 static_cast<int>(args[0].size()), args[0].data());
    PrintUsage(stderr);
    return 1;
  }
  PrintCommandUsage(*c, stdout);
  return 0;
}

// ---------------------------------------------------------------------------
// info

std::string Format(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}

std::string Plural(size_t n, std::string_view one, std::string_view many) {
  return std::to_string(n) + " " + std::string(n == 1 ? one : many);
}

void PrintClip(const Project& project, const Clip& clip) {
  size_t dof_channels = 0, env_channels = 0, keys = 0;
  for (const auto& ch : clip.channels) {
    (ch.kind == ChannelKind::kDof ? dof_channels : env_channels) += 1;
    keys += static_cast<size_t>(ch.curve.KeyCount());
  }
  std::string line = "  " + clip.name;
  if (!clip.character.empty()) line += " (" + clip.character + ")";
  line += ": " + Format("%.3f s", clip.duration) + " at " + Format("%g fps", clip.frame_rate) +
          ", " + Plural(static_cast<size_t>(clip.FrameCount()), "frame", "frames");
  if (clip.loop) line += ", loops";
  line += ", " + Plural(clip.channels.size(), "channel", "channels") + " (" +
          std::to_string(dof_channels) + " DOF, " + std::to_string(env_channels) +
          " environment), " + Plural(keys, "key", "keys");
  if (const auto* skeleton = project.SkeletonFor(clip); skeleton != nullptr) {
    line += "; animates " + std::to_string(dof_channels) + " of " +
            std::to_string(skeleton->DofCount()) + " DOFs";
  }
  std::printf("%s\n", line.c_str());
}

void PrintProject(const Project& p, const std::string& path) {
  using kinevo::core::PlayMode;
  std::printf("%s: project \"%s\"\n", path.c_str(), p.name.c_str());
  std::printf("scene: %s, %s, %s, %s\n", Plural(p.scene.nodes.size(), "node", "nodes").c_str(),
              Plural(p.scene.characters.size(), "character", "characters").c_str(),
              Plural(p.scene.props.size(), "prop", "props").c_str(),
              Plural(p.scene.cameras.size(), "camera", "cameras").c_str());

  std::printf("characters: %zu\n", p.scene.characters.size());
  for (const auto& c : p.scene.characters) {
    std::printf("  %s: %s, %s\n", c.name.c_str(),
                Plural(static_cast<size_t>(c.skeleton.JointCount()), "joint", "joints").c_str(),
                Plural(static_cast<size_t>(c.skeleton.DofCount()), "DOF", "DOFs").c_str());
  }

  std::printf("clips: %zu\n", p.clips.size());
  for (const Clip& clip : p.clips) PrintClip(p, clip);

  static constexpr const char* kPropKinds[] = {"box", "target", "door", "barrier", "bridge"};
  for (const auto& prop : p.scene.props) {
    std::printf("prop %s: %s, %g x %g x %g m\n", prop.name.c_str(),
                kPropKinds[static_cast<int>(prop.kind)], prop.size.x, prop.size.y, prop.size.z);
  }
  for (const auto& cam : p.scene.cameras) {
    std::printf("camera %s: vertical field of view %.1f degrees\n", cam.name.c_str(),
                cam.fov_y * 57.29577951308232);
  }

  const auto& tl = p.timeline;
  const char* mode = tl.mode == PlayMode::kOnce   ? "plays once"
                     : tl.mode == PlayMode::kLoop ? "loops"
                                                  : "plays ping-pong";
  std::printf("timeline: %.3f s to %.3f s at %g fps, %s, %s\n", tl.start, tl.end, tl.frame_rate,
              mode, Plural(tl.tracks.size(), "track", "tracks").c_str());
  for (const auto& track : tl.tracks) {
    std::string strips;
    for (const auto& s : track.strips) {
      strips += (strips.empty() ? "" : ", ") + s.clip + Format(" @%.2f s", s.start);
    }
    std::printf("  track %s (%s): weight %g%s, %s%s%s\n", track.name.c_str(),
                track.character.c_str(), track.weight, track.mute ? ", muted" : "",
                Plural(track.strips.size(), "strip", "strips").c_str(), strips.empty() ? "" : ": ",
                strips.c_str());
  }
}

int RunInfo(Args args) {
  const Subcommand& self = *FindSubcommand("info");
  if (!args.empty() && IsHelpFlag(args[0])) {
    PrintCommandUsage(self, stdout);
    return 0;
  }
  if (args.size() != 1) {
    return UsageError(self, args.empty() ? "missing PROJECT"
                                         : "expected one PROJECT, got " +
                                               std::to_string(args.size()) + " arguments");
  }
  const std::string path(args[0]);
  Expected<Project> project = kinevo::core::LoadProject(path);
  if (!project) {
    std::fprintf(stderr, "kinevo-cli info: %s\n", project.message().c_str());
    return 1;
  }
  PrintProject(*project, path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // FBX, Collada and Assimp's other formats are read in a kinevo-import
  // process, so a file that aborts Assimp ends that process, not this one.
  kinevo::core::SetImportWorker(kinevo::core::ExecutableBeside("kinevo-import"));
  const std::vector<std::string_view> all(argv + 1, argv + argc);
  if (all.empty()) {
    PrintUsage(stderr);
    return 1;
  }
  if (IsHelpFlag(all[0])) {
    PrintUsage(stdout);
    return 0;
  }
  const Subcommand* command = FindSubcommand(all[0]);
  if (command == nullptr) {
    std::fprintf(stderr, "kinevo-cli: unknown command '%.*s'\n", static_cast<int>(all[0].size()),
                 all[0].data());
    std::fprintf(stderr, "Run 'kinevo-cli --help' for the list of commands.\n");
    return 1;
  }
  return command->run(Args(all).subspan(1));
}

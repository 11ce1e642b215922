// ftncfm_counterexample_figure: the picture of docs/counterexamples.md (the paper's Figure 3 on
// the benchmark). For one task per family, the expert runs to a mid-episode step; that state and
// each template's counterexample of it (validated on the simulator, as stage 2 does) are rendered
// side by side, one row per task. Prints each instruction's parse and each template's edit, or
// why it has none.
// Usage: ftncfm_counterexample_figure [--out docs/images/counterexamples.png] [--seed 0]
//          [--step 6] [--size 128] [--tasks reach_red_cube,push_red_cube_left_of_plate,...]
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ftncfm_contrast/counterexample_generator.h"
#include "ftncfm_contrast/data_dir.h"
#include "ftncfm_contrast/instruction_parser.h"
#include "ftncfm_contrast/parse_json.h"
#include "ftncfm_contrast/scene_resolution.h"
#include "ftncfm_core/help_request.h"
#include "ftncfm_sim/expert_policy.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm;
using namespace ftncfm::contrast;

namespace {

const char kUsage[] =
    "usage: ftncfm_counterexample_figure [--out PNG] [--seed N] [--step K] [--size PIXELS]\n"
    "                                    [--tasks TASK,TASK,...]\n";
const int kLabelHeight = 16;

cv::Mat toBgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

void text(cv::Mat& m, const std::string& s, int x, int y) {
  cv::putText(m, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, 0.36, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
}

cv::Mat tile(const cv::Mat& frame, const std::string& label, int size, bool refused = false) {
  cv::Mat t(size + kLabelHeight, size, CV_8UC3, cv::Scalar(255, 255, 255));
  if (!frame.empty()) {
    cv::Mat scaled;
    cv::resize(frame, scaled, cv::Size(size, size), 0, 0, cv::INTER_AREA);
    scaled.copyTo(t(cv::Rect(0, 0, size, size)));
  } else {
    t(cv::Rect(0, 0, size, size)).setTo(cv::Scalar(200, 200, 200));
    text(t, "no edit", 6, size / 2);
  }
  // A refused edit is crossed out in red: the simulator did not confirm the contradiction.
  if (refused) {
    cv::rectangle(t, cv::Rect(0, 0, size, size), cv::Scalar(0, 0, 220), 2);
    cv::line(t, cv::Point(0, 0), cv::Point(size - 1, size - 1), cv::Scalar(0, 0, 220), 1);
  }
  text(t, label, 3, size + 12);
  return t;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct ExpertState {
  sim::SceneSpec scene;
  std::vector<double> joints;
  std::vector<float> action;
};

ExpertState runExpert(const std::string& task, uint64_t seed, int steps) {
  sim::RenderOptions none;
  none.backend = "none";
  sim::SimEnv env(sim::makeScene(task, seed), none);
  sim::ExpertPolicy expert(&env);
  expert.reset(env.spec().instruction);
  for (int k = 0; k < steps; ++k) env.step(expert.act(env.observe()));
  return {env.currentSpec(), env.jointPositions(), expert.act(env.observe())};
}

TemplateContext contextFor(const InstructionParse& parse, const Lexicon& lexicon,
                           const ExpertState& s, const GeneratorParams& params) {
  const auto key = resolveSceneObject(parse.key, s.scene, lexicon);
  if (!key.ok()) throw std::runtime_error(key.error());
  std::string reference;
  if (parse.reference) {
    const auto ref = resolveSceneObject(*parse.reference, s.scene, lexicon);
    if (ref.ok()) reference = ref.value().name;
  }
  return TemplateContext{parse,     lexicon,          s.scene, s.joints, key.value().name,
                         reference, params.templates, 0};
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "docs/images/counterexamples.png";
  std::vector<std::string> tasks = {"reach_red_cube", "push_red_cube_left_of_plate",
                                    "pick_ball_into_bowl"};
  uint64_t seed = 0;
  int step = 6, size = 128;
  if (printUsageIfHelpRequested(argc, argv, kUsage)) return 0;
  try {
    for (int i = 1; i < argc; i += 2) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
      const std::string v = argv[i + 1];
      if (a == "--out")
        out = v;
      else if (a == "--seed")
        seed = std::stoull(v);
      else if (a == "--step")
        step = std::stoi(v);
      else if (a == "--size")
        size = std::stoi(v);
      else if (a == "--tasks")
        tasks = split(v);
      else
        throw std::invalid_argument("unknown option " + a);
    }
  } catch (const std::exception& e) {
    std::cerr << "ftncfm_counterexample_figure: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const InstructionParser parser(Lexicon::load(defaultDataDir()));
    const GeneratorParams params;
    std::vector<cv::Mat> rows;
    for (const auto& task : tasks) {
      const ExpertState s = runExpert(task, seed, step);
      const ParseResult parse = parser.parse(s.scene.instruction);
      if (!parse.ok())
        throw std::runtime_error(task + ": '" + s.scene.instruction +
                                 "' does not parse: " + parse.error().reason);
      std::cout << task << " (seed " << seed << ", step " << step << "): \"" << s.scene.instruction
                << "\"\n  parse: " << toJson(parse.value()).dump() << "\n";
      sim::SimEnv env(s.scene);  // the recorder's camera at 128 x 128
      placeScene(env, s.scene, s.joints, s.action[3], params.validation.settle_steps);
      std::vector<cv::Mat> tiles = {tile(toBgr(env.render()), "original", size)};
      for (const auto& name : templateNames()) {
        const auto r = generateCounterexamples(env, s.scene, s.joints, s.action, parse.value(),
                                               parser.lexicon(), {name}, params, seed);
        if (r.ok()) {
          // The environment holds the validated edit, settled: V'.
          tiles.push_back(tile(toBgr(env.render()), name, size));
          std::cout << "  " << name << ": " << r.value().front().description << " -- "
                    << r.value().front().validation.reason << "\n";
        } else {
          // Show what the template's first choice would have been, marked as refused.
          std::cout << "  " << name << ": none -- " << r.error() << "\n";
          cv::Mat refused;
          try {
            const TemplateContext context = contextFor(parse.value(), parser.lexicon(), s, params);
            const TemplateEdit edit = makeTemplate(name)->apply(context);
            placeScene(env, edit.spec, s.joints, s.action[3], params.validation.settle_steps);
            refused = toBgr(env.render());
          } catch (const std::exception&) {
            // no edit at all: the tile stays blank
          }
          tiles.push_back(tile(refused, name + " (refused)", size, true));
        }
      }
      cv::Mat row;
      cv::hconcat(tiles, row);
      cv::Mat header(kLabelHeight + 4, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
      text(header, task + ": \"" + s.scene.instruction + "\" (step " + std::to_string(step) + ")",
           3, 14);
      cv::Mat block;
      cv::vconcat(std::vector<cv::Mat>{header, row}, block);
      rows.push_back(block);
    }
    cv::Mat figure;
    cv::vconcat(rows, figure);
    if (!cv::imwrite(out, figure)) throw std::runtime_error("cannot write " + out);
    std::cout << "wrote " << out << " (" << figure.cols << "x" << figure.rows << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ftncfm_counterexample_figure: " << e.what() << std::endl;
    return 1;
  }
}

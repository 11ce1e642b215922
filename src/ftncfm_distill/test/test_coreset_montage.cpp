// The coreset montage (ftncfm_coreset_montage): families, the seeded choice, the layout (the
// montage's size, the synthetic and nearest tiles equal to their images upscaled), the PNG, and the
// command's errors; on two tiny caches written here (the toy data set and a hand-made coreset).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_core/toy_dataset.h"
#include "ftncfm_distill/coreset_montage.h"

namespace ftncfm::distill {
namespace {

constexpr int kSynW = 6, kSynH = 5;  // the coreset's images; the toy data set's are 8 x 8

Image patterned(int width, int height, int salt) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    image.rgb[i] = static_cast<uint8_t>((i * 37 + salt * 91 + 11) % 256);
  }
  return image;
}

struct Fixture {
  test::TempDir dir{"coreset_montage", test::TempDir::kPerTest};
  std::string manifest, coreset_cache, dataset_cache;
  Dataset real, coreset;
  nlohmann::json doc;

  Fixture() {
    ToyDatasetOptions toy;
    toy.episodes = 3;
    toy.steps_per_episode = 4;
    toy.image_size = 8;
    toy.validation_episodes = 1;
    real = makeToyDataset(toy);
    dataset_cache = dir.file("dataset.ftds");
    const std::string data_id = saveDatasetCache(real, dataset_cache);

    const std::vector<std::string> tasks = {"reach_red_cube", "push_red_cube_left_of_plate",
                                            "reach_yellow_ball", "pick_ball_into_bowl",
                                            "place_cube_on_pad"};
    coreset.state_names = real.state_names;
    coreset.action_names = real.action_names;
    coreset.control_rate_hz = real.control_rate_hz;
    nlohmann::json samples = nlohmann::json::array();
    for (size_t k = 0; k < tasks.size(); ++k) {
      Sample s;
      s.id = {"coreset", static_cast<uint32_t>(k), 0};
      s.task = tasks[k];
      s.obs.instruction = tasks[k];
      s.obs.image = patterned(kSynW, kSynH, static_cast<int>(k));
      s.obs.state = {0.5f, 0.5f};
      s.action = {0.0f, 0.0f};
      coreset.train_indices.push_back(k);
      coreset.samples.push_back(s);
      samples.push_back({{"id", s.id.str()},
                         {"task", s.task},
                         {"instruction", s.task},
                         {"nearest_real_id", real.samples[k].id.str()},
                         {"nearest_real_distance", 0.1 * static_cast<double>(k + 1)},
                         {"init_real_id", k == 2 ? "" : real.samples[k + 5].id.str()}});
    }
    coreset_cache = dir.file("coreset.ftds");
    saveDatasetCache(coreset, coreset_cache);
    doc = {{"format", "ftncfm_coreset_manifest"},
           {"version", 1},
           {"dataset", {{"path", dataset_cache}, {"id", data_id}}},
           {"samples", samples}};
    manifest = dir.file("manifest.json");
    writeManifest();
  }
  void writeManifest() const { std::ofstream(manifest) << doc.dump(1) << "\n"; }

  CoresetMontageSpec spec(const std::string& out = "montage.png") const {
    CoresetMontageSpec s;
    s.manifest_path = manifest;
    s.coreset_path = coreset_cache;
    s.dataset_path = dataset_cache;
    s.out_path = dir.file(out);
    return s;
  }
};

void expectTileIsImage(const Image& montage, const MontageTile& tile, const Image& image,
                       int scale) {
  ASSERT_EQ(tile.width, image.width * scale);
  ASSERT_EQ(tile.height, image.height * scale);
  ASSERT_LE(tile.x + tile.width, montage.width);
  ASSERT_LE(tile.y + tile.height, montage.height);
  for (int r = 0; r < tile.height; ++r) {
    for (int c = 0; c < tile.width; ++c) {
      const uint8_t* got = montage.pixel(tile.x + c, tile.y + r);
      const uint8_t* want = image.pixel(c / scale, r / scale);
      for (int ch = 0; ch < 3; ++ch) {
        ASSERT_EQ(got[ch], want[ch]) << "pixel (" << c << ", " << r << ") channel " << ch;
      }
    }
  }
}

TEST(CoresetMontage, FamiliesAsTheTablesNameThem) {
  EXPECT_EQ(taskFamily("reach_red_cube"), "reach");
  EXPECT_EQ(taskFamily("push_purple_cube_right_of_bowl"), "push");
  EXPECT_EQ(taskFamily("pick_ball_into_bowl"), "pick/place");
  EXPECT_EQ(taskFamily("place_cylinder_on_plate"), "pick/place");
  EXPECT_EQ(taskFamily("stack"), "stack");
  EXPECT_TRUE(familyBefore("reach", "push"));
  EXPECT_TRUE(familyBefore("push", "pick/place"));
  EXPECT_TRUE(familyBefore("pick/place", "aaa"));
  EXPECT_FALSE(familyBefore("pick/place", "reach"));
}

TEST(CoresetMontage, SeededChoicePerFamily) {
  std::vector<MontageSample> samples;
  for (int i = 0; i < 30; ++i) {
    MontageSample s;
    s.id = "coreset/" + std::to_string(i) + "/0";
    s.task = i % 3 == 0 ? "reach_x" : i % 3 == 1 ? "place_y" : "push_z";
    s.nearest_distance = i;
    samples.push_back(s);
  }
  const auto a = chooseMontageSamples(samples, 4, 7);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0].family, "reach");
  EXPECT_EQ(a[1].family, "push");
  EXPECT_EQ(a[2].family, "pick/place");
  for (const MontageFamily& f : a) {
    EXPECT_EQ(f.samples, 10u);
    ASSERT_EQ(f.shown.size(), 4u);
    for (const MontageSample& s : f.shown) EXPECT_EQ(taskFamily(s.task), f.family);
  }
  EXPECT_DOUBLE_EQ(a[0].median_nearest_distance, 13.5);  // 0, 3, ..., 27
  const auto again = chooseMontageSamples(samples, 4, 7);
  const auto other = chooseMontageSamples(samples, 4, 8);
  bool differs = false;
  for (size_t f = 0; f < a.size(); ++f) {
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(a[f].shown[i].id, again[f].shown[i].id);
      differs = differs || a[f].shown[i].id != other[f].shown[i].id;
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(chooseMontageSamples(samples, 50, 7)[0].shown.size(), 10u);
  EXPECT_THROW(chooseMontageSamples(samples, 0, 7), std::invalid_argument);
}

TEST(CoresetMontage, SizeAndTilesEqualTheImagesUpscaled) {
  const Fixture fx;
  CoresetMontageSpec spec = fx.spec();
  spec.scale = 3;
  const CoresetMontageResult result = makeCoresetMontage(spec);
  // reach: 2 samples, push: 1, pick/place: 2 -> 3 blocks, 2 triples wide; cells of the largest
  // image (the toy's 8 x 8) times 3.
  ASSERT_EQ(result.families.size(), 3u);
  EXPECT_EQ(result.families[0].family, "reach");
  EXPECT_EQ(result.families[0].shown.size(), 2u);
  EXPECT_EQ(result.families[1].shown.size(), 1u);
  EXPECT_EQ(result.families[2].shown.size(), 2u);
  EXPECT_NEAR(result.families[0].median_nearest_distance, 0.2, 1e-12);  // 0.1 and 0.3
  const int cell = 8 * 3;
  const int width = 2 * kMontagePad + 2 * (3 * cell + 2 * kMontagePad) + kMontageTripleGap;
  const int height =
      kMontagePad + 3 * (kMontageHeaderHeight + cell + kMontageLabelHeight + kMontagePad);
  const Image& image = result.montage.image;
  EXPECT_EQ(image.width, width);
  EXPECT_EQ(image.height, height);
  ASSERT_EQ(image.rgb.size(), static_cast<size_t>(width) * height * 3);

  std::map<std::string, const Sample*> by_id;
  for (const Sample& s : fx.coreset.samples) by_id[s.id.str()] = &s;
  for (const Sample& s : fx.real.samples) by_id[s.id.str()] = &s;
  ASSERT_EQ(result.montage.tiles.size(), 3u);
  for (size_t b = 0; b < result.families.size(); ++b) {
    const auto& shown = result.families[b].shown;
    ASSERT_EQ(result.montage.tiles[b].size(), shown.size());
    for (size_t t = 0; t < shown.size(); ++t) {
      const auto& tiles = result.montage.tiles[b][t];
      SCOPED_TRACE(shown[t].id);
      expectTileIsImage(image, tiles[0], by_id.at(shown[t].id)->obs.image, 3);
      expectTileIsImage(image, tiles[1], by_id.at(shown[t].nearest_id)->obs.image, 3);
      if (shown[t].init_id.empty()) {
        EXPECT_EQ(tiles[2].width, 0);
      } else {
        expectTileIsImage(image, tiles[2], by_id.at(shown[t].init_id)->obs.image, 3);
      }
    }
  }

  // The PNG holds the same pixels (OpenCV's BGR order).
  const cv::Mat png = cv::imread(spec.out_path, cv::IMREAD_COLOR);
  ASSERT_EQ(png.cols, width);
  ASSERT_EQ(png.rows, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const cv::Vec3b bgr = png.at<cv::Vec3b>(y, x);
      const uint8_t* rgb = image.pixel(x, y);
      ASSERT_TRUE(bgr[2] == rgb[0] && bgr[1] == rgb[1] && bgr[0] == rgb[2]) << x << ", " << y;
    }
  }
  const nlohmann::json summary = nlohmann::json::parse(result.summary_json);
  EXPECT_EQ(summary["montage"], spec.out_path);
  EXPECT_EQ(summary["families"]["pick/place"]["samples"], 2);
  EXPECT_EQ(summary["families"]["push"]["shown"], 1);
}

TEST(CoresetMontage, ScaleOneAndFewerPerFamily) {
  const Fixture fx;
  CoresetMontageSpec spec = fx.spec("sub/dir/small.png");
  spec.scale = 1;
  spec.per_family = 1;
  const CoresetMontageResult result = makeCoresetMontage(spec);
  for (const MontageFamily& f : result.families) EXPECT_EQ(f.shown.size(), 1u);
  EXPECT_EQ(result.montage.image.width, 2 * kMontagePad + 3 * 8 + 2 * kMontagePad);
  EXPECT_EQ(result.montage.tiles[0][0][0].width, kSynW);
  EXPECT_EQ(result.montage.tiles[0][0][0].height, kSynH);
  EXPECT_FALSE(cv::imread(spec.out_path).empty());
}

void expectError(const CoresetMontageSpec& spec, const std::string& needle) {
  try {
    makeCoresetMontage(spec);
    ADD_FAILURE() << "no error; expected one naming " << needle;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CoresetMontage, ErrorsNameTheFileOrTheId) {
  Fixture fx;
  CoresetMontageSpec missing = fx.spec();
  missing.manifest_path = fx.dir.file("nothing.json");
  expectError(missing, "nothing.json");
  missing = fx.spec();
  missing.dataset_path = fx.dir.file("nothing.ftds");
  expectError(missing, "nothing.ftds");
  // A data set other than the manifest's.
  CoresetMontageSpec swapped = fx.spec();
  swapped.dataset_path = fx.coreset_cache;
  expectError(swapped, "was made from data set");
  // Ids that are not there.
  fx.doc["samples"][1]["nearest_real_id"] = "toy.bag/99/0";
  fx.writeManifest();
  expectError(fx.spec(), "toy.bag/99/0");
  fx.doc["samples"][1]["id"] = "coreset/77/0";
  fx.writeManifest();
  expectError(fx.spec(), "coreset/77/0");
  fx.doc["samples"][0].erase("nearest_real_distance");
  fx.writeManifest();
  expectError(fx.spec(), "nearest_real_distance");
}

struct CliRun {
  int status = -1;
  std::string output;
};

CliRun run(const test::TempDir& dir, const std::string& arguments) {
  const std::string log = dir.file("cli.log");
  const std::string command =
      std::string(MONTAGE_CLI) + " " + arguments + " > " + log + " 2> " + log + ".err";
  CliRun result;
  const int raw = std::system(command.c_str());
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  for (const std::string& file : {log, log + ".err"}) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    result.output += text.str();
  }
  return result;
}

TEST(CoresetMontage, Command) {
  Fixture fx;
  const std::string out = fx.dir.file("cli.png");
  const std::string args = "--manifest " + fx.manifest + " --coreset " + fx.coreset_cache +
                           " --dataset " + fx.dataset_cache + " --out " + out;
  CliRun help = run(fx.dir, args + " --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("usage: ftncfm_coreset_montage"), std::string::npos);
  EXPECT_FALSE(std::ifstream(out).good());
  EXPECT_EQ(run(fx.dir, args + " --bogus 1").status, 2);
  EXPECT_EQ(run(fx.dir, args + " --scale 0").status, 2);
  EXPECT_EQ(run(fx.dir, "--manifest " + fx.manifest).status, 2);
  EXPECT_FALSE(std::ifstream(out).good());

  const CliRun ok = run(fx.dir, args + " --per-family 2 --seed 3");
  ASSERT_EQ(ok.status, 0) << ok.output;
  const nlohmann::json summary = nlohmann::json::parse(ok.output);
  EXPECT_EQ(summary["montage"], out);
  EXPECT_EQ(summary["seed"], 3);
  EXPECT_TRUE(std::ifstream(out).good());

  fx.doc["samples"][3]["init_real_id"] = "toy.bag/42/1";
  fx.writeManifest();
  const CliRun bad = run(fx.dir, args + " --per-family 4");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("toy.bag/42/1"), std::string::npos) << bad.output;
}

// The summary's drift figures: a difference of one level in every byte is 1/255; a flat image
// has no Laplacian, a single bright interior pixel has 4 * 255 at itself and 255 at its four
// neighbours (all interior here), over 3 x 3 interior pixels and 3 channels.
TEST(CoresetMontage, DriftFigures) {
  Image a;
  a.width = 5;
  a.height = 5;
  a.rgb.assign(5 * 5 * 3, 100);
  Image b = a;
  for (uint8_t& v : b.rgb) v = 101;
  EXPECT_DOUBLE_EQ(meanAbsoluteDifference(a, b), 1.0 / 255.0);
  EXPECT_DOUBLE_EQ(meanAbsoluteLaplacian(a), 0.0);
  Image spot;
  spot.width = 5;
  spot.height = 5;
  spot.rgb.assign(5 * 5 * 3, 0);
  for (int c = 0; c < 3; ++c) spot.pixel(2, 2)[c] = 255;
  EXPECT_NEAR(meanAbsoluteLaplacian(spot), (4.0 + 4.0) / 9.0, 1e-12);
  Image small = a;
  small.width = 4;
  small.rgb.resize(4 * 5 * 3);
  EXPECT_THROW(meanAbsoluteDifference(a, small), std::invalid_argument);
}

// VectorDrift by hand: differences 1 and 3 (mean 2) over a std of 4 -> 0.5; a dimension of std 0
// keeps the raw mean; a sign flip only where the product is negative (a zero is none).
TEST(CoresetMontage, VectorDriftByHand) {
  VectorDrift drift;
  drift.add({1.0f, -2.0f, 0.0f}, {0.0f, 1.0f, 3.0f});
  drift.add({-3.0f, 1.0f, 5.0f}, {0.0f, 2.0f, -1.0f});
  EXPECT_EQ(drift.count(), 2u);
  const std::vector<double> in_std = drift.meanAbsDifferenceInStd({4.0, 0.0, 1.0});
  ASSERT_EQ(in_std.size(), 3u);
  EXPECT_DOUBLE_EQ(in_std[0], 0.5);  // (1 + 3) / 2 / 4
  EXPECT_DOUBLE_EQ(in_std[1], 2.0);  // (3 + 1) / 2, std 0: raw
  EXPECT_DOUBLE_EQ(in_std[2], 4.5);  // (3 + 6) / 2
  const std::vector<double> flips = drift.signFlipFraction();
  EXPECT_DOUBLE_EQ(flips[0], 0.0);  // the inits are zero
  EXPECT_DOUBLE_EQ(flips[1], 0.5);  // -2 against 1 flips, 1 against 2 does not
  EXPECT_DOUBLE_EQ(flips[2], 0.5);  // 5 against -1 flips, 0 against 3 does not
  EXPECT_THROW(drift.add({1.0f}, {1.0f}), std::invalid_argument);
  EXPECT_THROW(drift.add({1.0f, 2.0f, 3.0f}, {1.0f, 2.0f}), std::invalid_argument);
  EXPECT_THROW(drift.meanAbsDifferenceInStd({1.0}), std::invalid_argument);
}

// The stds are the training samples' only (population std), per dimension.
TEST(CoresetMontage, TrainingStdsIgnoreTheValidationSplit) {
  Dataset data;
  for (float v : {1.0f, 3.0f, 100.0f}) {
    Sample s;
    s.obs.state = {v, 2.0f};
    s.action = {-v};
    data.samples.push_back(s);
  }
  data.train_indices = {0, 1};
  data.validation_indices = {2};
  const std::vector<double> states = trainingStateStds(data);
  ASSERT_EQ(states.size(), 2u);
  EXPECT_DOUBLE_EQ(states[0], 1.0);
  EXPECT_DOUBLE_EQ(states[1], 0.0);
  const std::vector<double> actions = trainingActionStds(data);
  ASSERT_EQ(actions.size(), 1u);
  EXPECT_DOUBLE_EQ(actions[0], 1.0);
}

// The summary's state and action drift: reach has one sample with an init (the other has none),
// so its figures are that pair's |synthetic - init| over the training stds; the coreset's actions
// are zero, so no action flips sign.
TEST(CoresetMontage, SummaryHasTheStateAndActionDriftFromTheInits) {
  const Fixture fx;
  const CoresetMontageResult result = makeCoresetMontage(fx.spec());
  const nlohmann::json summary = nlohmann::json::parse(result.summary_json);
  EXPECT_EQ(summary["state_names"], fx.real.state_names);
  EXPECT_EQ(summary["action_names"], fx.real.action_names);
  const nlohmann::json& reach = summary["families"]["reach"];
  const std::vector<double> state_stds = trainingStateStds(fx.real);
  const std::vector<double> action_stds = trainingActionStds(fx.real);
  const Sample& init = fx.real.samples[5];
  const Sample& synthetic = fx.coreset.samples[0];
  ASSERT_EQ(reach["state_drift_in_std"].size(), fx.real.state_names.size());
  ASSERT_EQ(reach["action_drift_in_std"].size(), fx.real.action_names.size());
  for (size_t d = 0; d < state_stds.size(); ++d) {
    ASSERT_GT(state_stds[d], 0.0);
    EXPECT_NEAR(reach["state_drift_in_std"][d].get<double>(),
                std::abs(synthetic.obs.state[d] - init.obs.state[d]) / state_stds[d], 1e-6);
  }
  for (size_t d = 0; d < action_stds.size(); ++d) {
    ASSERT_GT(action_stds[d], 0.0);
    EXPECT_NEAR(reach["action_drift_in_std"][d].get<double>(),
                std::abs(init.action[d]) / action_stds[d], 1e-6);
    EXPECT_EQ(reach["action_sign_flip_fraction"][d].get<double>(), 0.0);
  }
}

}  // namespace
}  // namespace ftncfm::distill

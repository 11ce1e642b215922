#include "ftncfm_influence/influence_results.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "ftncfm_core/job_files.h"

namespace ftncfm::influence {
namespace {

using nlohmann::json;

json toJson(const LissaParams& s) {
  return {{"depth", s.depth},
          {"damping", s.damping},
          {"minibatch_size", s.minibatch_size},
          {"repeats", s.repeats},
          {"scale", s.scale},
          {"scale_margin", s.scale_margin},
          {"power_iterations", s.power_iterations},
          {"power_batch_size", s.power_batch_size},
          {"hessian", hessianKindName(s.hessian)},
          {"gauss_newton_jvp", gaussNewtonJvpName(s.gauss_newton_jvp)},
          {"jvp_relative_step", s.jvp_relative_step},
          {"seed", s.seed}};
}

LissaParams lissaFromJson(const json& j) {
  LissaParams s;
  s.depth = j.at("depth");
  s.damping = j.at("damping");
  s.minibatch_size = j.at("minibatch_size");
  s.repeats = j.at("repeats");
  s.scale = j.at("scale");
  s.scale_margin = j.at("scale_margin");
  s.power_iterations = j.at("power_iterations");
  s.power_batch_size = j.at("power_batch_size");
  s.hessian = hessianKindFromName(j.at("hessian").get<std::string>());
  // Files written before the JVP choice existed used forward mode.
  s.gauss_newton_jvp = gaussNewtonJvpFromName(j.value("gauss_newton_jvp", "forward_mode"));
  s.jvp_relative_step = j.value("jvp_relative_step", s.jvp_relative_step);
  s.seed = j.at("seed");
  return s;
}

json toJson(const ContrastSummary& c) {
  return {{"beta", c.beta},
          {"normalize_delta", c.normalize_delta},
          {"sigma", c.sigma},
          {"gamma", c.gamma},
          {"counterexamples_per_elite", c.counterexamples_per_elite},
          {"templates", c.templates},
          {"elites", c.elites},
          {"scene_counterexamples", c.scene_counterexamples},
          {"language_counterexamples", c.language_counterexamples},
          {"unrefined_elites", c.unrefined_elites},
          {"fraction_original_more_helpful", c.fraction_original_more_helpful},
          {"seed", c.seed},
          {"seconds", c.seconds}};
}

ContrastSummary contrastFromJson(const json& j) {
  ContrastSummary c;
  c.refined = true;
  c.beta = j.at("beta");
  c.normalize_delta = j.at("normalize_delta");
  c.sigma = j.at("sigma");
  c.gamma = j.at("gamma");
  c.counterexamples_per_elite = j.at("counterexamples_per_elite");
  c.templates = j.at("templates").get<std::vector<std::string>>();
  c.elites = j.at("elites");
  c.scene_counterexamples = j.at("scene_counterexamples");
  c.language_counterexamples = j.at("language_counterexamples");
  c.unrefined_elites = j.at("unrefined_elites");
  c.fraction_original_more_helpful = j.at("fraction_original_more_helpful");
  c.seed = j.at("seed");
  c.seconds = j.at("seconds");
  return c;
}

}  // namespace

void writeInfluenceResults(const InfluenceResults& r, const std::string& path) {
  json tasks = json::array();
  for (const auto& t : r.tasks) {
    tasks.push_back({{"task", t.task},
                     {"validation_samples", t.validation_samples},
                     {"scored_samples", t.scored_samples},
                     {"scale", t.scale},
                     {"damping", t.damping},
                     {"effective_damping", t.effective_damping},
                     {"lambda_max", t.lambda_max},
                     {"final_residual", t.final_residual},
                     {"seconds", t.seconds}});
  }
  json records = json::array();
  for (const auto& row : r.records) {
    records.push_back({{"id", row.id.str()},
                       {"task", row.task},
                       {"sample_index", row.sample_index},
                       {"base_score", row.base_score},
                       {"elite", row.elite},
                       {"score_i", row.score_i},
                       {"score_contrast", row.score_contrast},
                       {"delta", row.delta},
                       {"counterexample_template", row.counterexample_template},
                       {"counterexample_description", row.counterexample_description},
                       {"refined_weight", row.refined_weight},
                       {"sampling_probability", row.sampling_probability},
                       {"worker_id", row.worker_id}});
  }
  json shards = json::array();
  for (const auto& s : r.shards) {
    shards.push_back({{"id", s.id},
                      {"task", s.task},
                      {"begin", s.begin},
                      {"end", s.end},
                      {"attempts", s.attempts},
                      {"scored_by", s.scored_by}});
  }
  json doc = {{"format", "ftncfm_influence_results"},
              {"version", 1},
              {"dataset_id", r.dataset_id},
              {"model_id", r.model_id},
              {"dataset_path", r.dataset_path},
              {"model_path", r.model_path},
              {"chunk_size", r.chunk_size},
              {"scoring_method", r.scoring_method},
              {"batch_tasks", r.batch_tasks},
              {"chunks_per_shard", r.chunks_per_shard},
              {"elite_fraction", r.elite_fraction},
              {"lissa", toJson(r.lissa)},
              {"seconds", r.seconds},
              {"tasks", tasks},
              {"shards", shards},
              {"records", records}};
  if (r.contrast.refined) doc["contrast"] = toJson(r.contrast);

  // nlohmann writes doubles in shortest round-trip form: a score read back is the same double.
  writeFileAtomically(path, doc.dump(1));
}

std::string lissaParamsText(const LissaParams& lissa) { return toJson(lissa).dump(); }

InfluenceResults readInfluenceResults(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open influence results " + path);
  try {
    const json doc = json::parse(in);
    if (doc.value("format", "") != "ftncfm_influence_results") {
      throw std::runtime_error("not an influence results file");
    }
    InfluenceResults r;
    r.dataset_id = doc.at("dataset_id");
    r.model_id = doc.at("model_id");
    r.dataset_path = doc.at("dataset_path");
    r.model_path = doc.at("model_path");
    r.chunk_size = doc.at("chunk_size");
    r.chunks_per_shard = doc.at("chunks_per_shard");
    r.elite_fraction = doc.at("elite_fraction");
    // Absent from files written before these were recorded: they were exact and task by task.
    r.scoring_method = doc.value("scoring_method", std::string("exact"));
    r.batch_tasks = doc.value("batch_tasks", false);
    r.lissa = lissaFromJson(doc.at("lissa"));
    r.seconds = doc.at("seconds");
    for (const auto& t : doc.at("tasks")) {
      TaskSolution s;
      s.task = t.at("task");
      s.validation_samples = t.at("validation_samples");
      s.scored_samples = t.at("scored_samples");
      s.scale = t.at("scale");
      s.damping = t.at("damping");
      s.effective_damping = t.at("effective_damping");
      s.lambda_max = t.at("lambda_max");
      s.final_residual = t.at("final_residual");
      s.seconds = t.at("seconds");
      r.tasks.push_back(std::move(s));
    }
    for (const auto& s : doc.at("shards")) {
      ShardLog log;
      log.id = s.at("id");
      log.task = s.at("task");
      log.begin = s.at("begin");
      log.end = s.at("end");
      log.attempts = s.at("attempts").get<std::vector<std::string>>();
      log.scored_by = s.at("scored_by");
      r.shards.push_back(std::move(log));
    }
    if (doc.contains("contrast")) r.contrast = contrastFromJson(doc.at("contrast"));
    for (const auto& j : doc.at("records")) {
      InfluenceRow row;
      row.id = SampleId::parse(j.at("id"));
      row.task = j.at("task");
      row.sample_index = j.at("sample_index");
      row.base_score = j.at("base_score");
      row.elite = j.at("elite");
      row.score_i = j.at("score_i");
      row.score_contrast = j.at("score_contrast");
      row.delta = j.value("delta", 0.0);
      row.counterexample_template = j.at("counterexample_template");
      row.counterexample_description = j.value("counterexample_description", std::string());
      row.refined_weight = j.at("refined_weight");
      row.sampling_probability = j.at("sampling_probability");
      row.worker_id = j.at("worker_id");
      r.records.push_back(std::move(row));
    }
    return r;
  } catch (const nlohmann::json::exception& err) {
    throw std::runtime_error("influence results " + path + ": " + err.what());
  } catch (const std::runtime_error& err) {
    throw std::runtime_error("influence results " + path + ": " + err.what());
  }
}

}  // namespace ftncfm::influence

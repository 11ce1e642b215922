// makeScene: randomized layouts per task family (declared in task_registry.h).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftncfm_sim/mjcf_builder.h"
#include "ftncfm_sim/object_catalog.h"
#include "ftncfm_sim/seeded_random.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {

namespace {

constexpr double kClearance = 0.04;  // free space between footprints
constexpr int kMaxAttempts = 1000;

struct Placed {
  ObjectSpec spec;
  double x, y;
};

bool inBounds(const ObjectSpec& o, double x, double y) {
  const double r = 0.5 * o.footprintRadius();
  return std::abs(x) <= Workspace::kObjectHalfX - r && std::abs(y) <= Workspace::kObjectHalfY - r;
}

bool clear(const std::vector<Placed>& placed, const ObjectSpec& o, double x, double y,
           double extra = 0.0) {
  for (const auto& p : placed)
    if (std::hypot(p.x - x, p.y - y) <
        p.spec.footprintRadius() + o.footprintRadius() + kClearance + extra)
      return false;
  return true;
}

double distanceToSegment(double px, double py, double ax, double ay, double bx, double by) {
  const double vx = bx - ax, vy = by - ay;
  const double len2 = vx * vx + vy * vy;
  double t = len2 > 0 ? ((px - ax) * vx + (py - ay) * vy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - (ax + t * vx), py - (ay + t * vy));
}

std::array<double, 4> yawQuat(double yaw) { return {{std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}}; }

// Unit vector from the reference towards the side a relation names (image frame: left = -x).
void relationAxis(const std::string& relation, double& ux, double& uy) {
  ux = uy = 0;
  if (relation == "left_of")
    ux = -1;
  else if (relation == "right_of")
    ux = 1;
  else if (relation == "in_front_of")
    uy = -1;
  else if (relation == "behind")
    uy = 1;
  else
    throw std::invalid_argument("no side axis for relation '" + relation + "'");
}

bool randomFree(SeededRandom& rng, const std::vector<Placed>& placed, const ObjectSpec& o,
                double& x, double& y) {
  for (int a = 0; a < kMaxAttempts; ++a) {
    x = rng.uniform(-Workspace::kObjectHalfX, Workspace::kObjectHalfX);
    y = rng.uniform(-Workspace::kObjectHalfY, Workspace::kObjectHalfY);
    if (inBounds(o, x, y) && clear(placed, o, x, y)) return true;
  }
  return false;
}

// One layout attempt; false if it could not place everything (the caller redraws).
bool tryLayout(const TaskInfo& task, SeededRandom& rng, std::vector<Placed>& placed) {
  placed.clear();
  const ObjectSpec key = poolObject(task.key_object);
  double x = 0, y = 0;
  // Segment the pushed object travels along (distractors keep out of it).
  double seg[4] = {0, 0, 0, 0};
  bool has_segment = false;
  if (task.family == "push") {
    const ObjectSpec ref = poolObject(task.reference_object);
    if (!randomFree(rng, placed, ref, x, y)) return false;
    placed.push_back({ref, x, y});
    double ux, uy;
    relationAxis(task.relation, ux, uy);
    const double along = ref.footprintRadius() + 0.055;
    const double gx = x + ux * along, gy = y + uy * along;
    const double side = rng.coin() ? 1.0 : -1.0;
    const double wx = -uy * side, wy = ux * side;  // across the relation axis
    const double off = rng.uniform(0.10, 0.13), jitter = rng.uniform(-0.01, 0.02);
    const double kx = gx + wx * off + ux * jitter, ky = gy + wy * off + uy * jitter;
    // The pusher starts behind the object: keep that spot on the table too.
    const double bx = kx + wx * (key.size[0] + 0.06), by = ky + wy * (key.size[0] + 0.06);
    if (!inBounds(key, kx, ky) || !clear(placed, key, kx, ky, -0.02)) return false;
    if (std::abs(bx) > Workspace::kObjectHalfX || std::abs(by) > Workspace::kObjectHalfY)
      return false;
    if (!inBounds(key, gx, gy)) return false;
    placed.insert(placed.begin(), {key, kx, ky});
    seg[0] = bx;
    seg[1] = by;
    seg[2] = gx;
    seg[3] = gy;
    has_segment = true;
  } else {
    if (!randomFree(rng, placed, key, x, y)) return false;
    placed.push_back({key, x, y});
    if (!task.reference_object.empty()) {
      const ObjectSpec ref = poolObject(task.reference_object);
      if (!randomFree(rng, placed, ref, x, y)) return false;
      placed.push_back({ref, x, y});
    }
  }
  // Distractors: the rest of the pool, 2 of them (3 for reach, which has no reference).
  std::vector<ObjectSpec> others;
  for (const auto& o : objectPool())
    if (o.name != task.key_object && o.name != task.reference_object) others.push_back(o);
  const size_t count = task.reference_object.empty() ? 3 : 2;
  for (size_t i = 0; i < count; ++i) {
    const size_t pick = rng.index(others.size());
    const ObjectSpec d = others[pick];
    others.erase(others.begin() + pick);
    bool ok = false;
    for (int a = 0; a < kMaxAttempts && !ok; ++a) {
      if (!randomFree(rng, placed, d, x, y)) return false;
      ok = !has_segment || distanceToSegment(x, y, seg[0], seg[1], seg[2], seg[3]) >
                               d.footprintRadius() + key.footprintRadius() + 0.03;
    }
    if (!ok) return false;
    placed.push_back({d, x, y});
  }
  return true;
}

}  // namespace

SceneSpec makeScene(const std::string& task_name, uint64_t seed) {
  const TaskInfo& task = findTask(task_name);
  SeededRandom rng(seed, task.name);
  SceneSpec spec;
  spec.task = task.name;
  spec.seed = seed;
  spec.instruction = task.phrasings[rng.index(task.phrasings.size())];
  spec.key_object = task.key_object;
  spec.reference_object = task.reference_object;
  spec.relation = task.relation;
  spec.gripper_start = {
      {rng.uniform(-0.04, 0.04), rng.uniform(0.10, 0.14), rng.uniform(0.14, 0.17)}};
  std::vector<Placed> placed;
  bool ok = false;
  for (int attempt = 0; attempt < 200 && !ok; ++attempt) ok = tryLayout(task, rng, placed);
  if (!ok)
    throw std::runtime_error("makeScene: no layout found for task " + task.name + " seed " +
                             std::to_string(seed));
  for (auto& p : placed) {
    ObjectSpec o = p.spec;
    o.pos = {{p.x, p.y, o.restHeight()}};
    // Cubes get a small random yaw (the gripper closes along x, so not up to 45 degrees).
    if (o.shape == "cube") o.quat = yawQuat(rng.uniform(-0.3, 0.3));
    spec.objects.push_back(o);
  }
  std::sort(spec.objects.begin(), spec.objects.end(),
            [](const ObjectSpec& a, const ObjectSpec& b) { return a.name < b.name; });
  spec.validate();
  return spec;
}

}  // namespace sim
}  // namespace ftncfm

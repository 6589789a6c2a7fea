#include "task_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "jumpopt/trajopt/contact_phases.hpp"

namespace jumpopt::io {

namespace {

TerrainStep readStep(const YamlValue& value) {
  const YamlMap map = value.map({"name", "x", "height", "mu"});
  TerrainStep step;
  step.name = map.required("name").name();
  const auto [x0, x1] = map.required("x").numberPair("m");
  step.x0 = x0;
  step.x1 = x1;
  step.height = map.required("height").number("m");
  if (auto v = map.optional("mu")) step.mu = v->positive();
  return step;
}

TerrainBox readBox(const YamlValue& value) {
  const YamlMap map = value.map({"name", "x", "z"});
  TerrainBox box;
  box.name = map.required("name").name();
  const auto [x0, x1] = map.required("x").numberPair("m");
  const auto [z0, z1] = map.required("z").numberPair("m");
  box.x0 = x0, box.x1 = x1, box.z0 = z0, box.z1 = z1;
  return box;
}

}  // namespace

void readTerrain(const YamlValue& value, trajopt::JumpTask& task) {
  const YamlMap map = value.map({"steps", "keep_out", "smoothing"});
  Terrain terrain;
  std::vector<YamlValue> steps, boxes;
  if (auto v = map.optional("steps")) steps = v->list();
  if (auto v = map.optional("keep_out")) boxes = v->list();
  for (const YamlValue& item : steps) terrain.steps.push_back(readStep(item));
  for (const YamlValue& item : boxes) terrain.keep_out.push_back(readBox(item));
  if (auto v = map.optional("smoothing")) terrain.smoothing = v->positive("m");
  try {
    checkTerrain(terrain, value.file());
  } catch (const InputError& e) {
    // The library's rule, reported at its field's line ("terrain.steps[1].x": that x).
    constexpr std::string_view kPrefix = "terrain.";
    const std::string_view field = e.field();
    if (!field.starts_with(kPrefix)) throw;
    value.failAt(field.substr(kPrefix.size()), e.message());
  }
  task.terrain = std::move(terrain);
}

namespace {

/// A phase's `surface:` entry, if it has one (parsePhase has checked the phase's keys).
std::optional<YamlValue> surfaceEntry(const YamlValue& phase) {
  for (auto it = phase.node().begin(); it != phase.node().end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == "surface")
      return YamlValue(it->second, phase.path() + ".surface", phase.file());
  return std::nullopt;
}

}  // namespace

void readPhaseSurfaces(const YamlValue& phases, trajopt::JumpTask& task) {
  const std::vector<YamlValue> items = phases.list();
  for (std::size_t p = 0; p < items.size(); ++p) {
    const std::optional<YamlValue> entry = surfaceEntry(items[p]);
    if (!entry) continue;
    const YamlValue& value = *entry;
    const int surface = task.terrain.findSurface(value.text());
    if (surface < -1)
      value.fail("no surface named '" + value.text() + "' (\"ground\" or a terrain.steps name)");
    if (!trajopt::startsWithTouchDown(task.phases, p))
      value.fail("no foot touches down at this phase's start: there is nothing to land on it");
    if (task.phases.size() > 1)
      task.phases[p].surface = surface;
    else if (surface != kBaseGround)
      value.fail("a single stance stands on the base ground (a surface needs a sequence)");
  }
}

void readLandingTargets(const YamlValue& value, trajopt::JumpTask& task) {
  if (!task.isSequence()) value.fail("landing targets are a sequence's (phases:)");
  for (const YamlValue& item : value.list()) {
    const YamlMap map = item.map({"point", "at", "x", "z", "tolerance"});
    trajopt::LandingTarget target;
    const YamlValue point = map.required("point");
    if (point.text() != "body") {
      target.foot = task.model.findFoot(point.text());
      if (target.foot < 0)
        point.fail("expected \"body\" or a foot's name, got '" + point.text() + "'");
    }
    const YamlValue at = map.required("at");
    if (at.text() != "end") {
      int found = -1;
      for (std::size_t p = 0; p < task.phases.size(); ++p)
        if (task.phases[p].name == at.text()) found = static_cast<int>(p);
      if (found < 0) at.fail("expected \"end\" or a phase's name, got '" + at.text() + "'");
      target.phase = found;
    }
    if (auto v = map.optional("x")) target.x = v->number("m");
    if (auto v = map.optional("z")) target.z = v->number("m");
    if (std::isnan(target.x) && std::isnan(target.z)) item.fail("expected x, z or both");
    target.tolerance = map.nonNegativeOr("tolerance", target.tolerance, "m");
    task.landing_targets.push_back(target);
  }
}

}  // namespace jumpopt::io

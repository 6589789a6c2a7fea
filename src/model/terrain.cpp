#include "jumpopt/model/terrain.hpp"

#include <algorithm>
#include <cmath>

#include "jumpopt/input_error.hpp"

namespace jumpopt {

double TerrainBox::outside(double x, double z) const {
  return std::max({x0 - x, x - x1, z0 - z, z - z1});
}

int Terrain::surfaceAt(double x) const {
  int found = kBaseGround;
  for (int i = 0; i < static_cast<int>(steps.size()); ++i)
    if (x >= steps[i].x0 && x <= steps[i].x1) found = i;
  return found;
}

int Terrain::findSurface(std::string_view name) const {
  if (name == kBaseGroundName) return kBaseGround;
  for (int i = 0; i < static_cast<int>(steps.size()); ++i)
    if (steps[i].name == name) return i;
  return -2;
}

std::string Terrain::surfaceName(int surface) const {
  return surface == kBaseGround ? std::string(kBaseGroundName) : steps.at(surface).name;
}

double Terrain::surfaceHeight(int surface, double x, double slope) const {
  return surface == kBaseGround ? x * std::tan(slope) : steps.at(surface).height;
}

double Terrain::surfaceFriction(int surface, double base_mu) const {
  return surface == kBaseGround ? base_mu : steps.at(surface).mu;
}

namespace {

std::string entry(const char* list, std::size_t i, const char* field) {
  return std::string("terrain.") + list + "[" + std::to_string(i) + "]." + field;
}

void checkInterval(double lo, double hi, const std::string& file, const std::string& field) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw InputError(file, field, "expected two finite numbers [lower, upper] in m");
  if (!(lo < hi))
    throw InputError(file, field,
                     "expected [lower, upper] with lower < upper, got [" + std::to_string(lo) +
                         ", " + std::to_string(hi) + "]");
}

void checkName(const std::string& name, const std::vector<std::string>& seen,
               const std::string& file, const std::string& field) {
  if (name.empty()) throw InputError(file, field, "expected a name");
  if (name == kBaseGroundName)
    throw InputError(file, field, "'ground' names the base ground: pick another name");
  if (std::count(seen.begin(), seen.end(), name) > 0)
    throw InputError(file, field, "the name '" + name + "' is used twice in terrain");
}

}  // namespace

void checkTerrain(const Terrain& terrain, const std::string& file) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < terrain.steps.size(); ++i) {
    const TerrainStep& s = terrain.steps[i];
    checkName(s.name, names, file, entry("steps", i, "name"));
    names.push_back(s.name);
    checkInterval(s.x0, s.x1, file, entry("steps", i, "x"));
    if (!std::isfinite(s.height))
      throw InputError(file, entry("steps", i, "height"), "expected a finite height in m");
    if (!(s.mu > 0.0))
      throw InputError(file, entry("steps", i, "mu"),
                       "expected a friction coefficient > 0 (infinity: no cone)");
    if (i > 0 && s.x0 < terrain.steps[i - 1].x1)
      throw InputError(file, entry("steps", i, "x"),
                       "steps must be listed in order of x and not overlap: this one starts at " +
                           std::to_string(s.x0) + " m, before '" + terrain.steps[i - 1].name +
                           "' ends at " + std::to_string(terrain.steps[i - 1].x1) + " m");
  }
  for (std::size_t i = 0; i < terrain.keep_out.size(); ++i) {
    const TerrainBox& b = terrain.keep_out[i];
    checkName(b.name, names, file, entry("keep_out", i, "name"));
    names.push_back(b.name);
    checkInterval(b.x0, b.x1, file, entry("keep_out", i, "x"));
    checkInterval(b.z0, b.z1, file, entry("keep_out", i, "z"));
  }
  if (!(terrain.smoothing > 0.0) || !std::isfinite(terrain.smoothing))
    throw InputError(file, "terrain.smoothing", "expected a width > 0 in m");
}

}  // namespace jumpopt

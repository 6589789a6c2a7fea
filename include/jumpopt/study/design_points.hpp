#pragma once
/// @file
/// The points of a design study (issue 23): a list of points in a space of named parameters (the
/// names a sweep varies, trajopt::applySweepParameter), in the order they are solved. Three ways
/// to make one:
///   - a Cartesian grid of `--vary NAME=START:STOP:STEP|V1,V2,...` axes, walked as a serpentine
///     (boustrophedon): the last axis runs fastest and turns back at each end, so consecutive
///     points are grid neighbours and each warm-starts from an adjacent solved point;
///   - a seeded sample of a box (Latin hypercube or Sobol), ordered as a nearest-neighbour chain;
///   - a CSV of points (a column per parameter), ordered as a nearest-neighbour chain.
/// Nothing here solves: design_study.hpp runs the points.
#include <cstdint>
#include <string>
#include <vector>

namespace jumpopt::study {

/// How the points were made (written into study.csv, so a reader knows whether it is a grid).
enum class StudyKind { Grid, Sample, List };
const char* toString(StudyKind kind);

/// The points of a study in run order. values[k][p] is parameter `names[p]` at point k.
struct StudyPoints {
  StudyKind kind = StudyKind::Grid;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  /// Grid only: each axis's values, ascending as the user wrote them (names' order).
  std::vector<std::vector<double>> axes;
  std::size_t size() const { return values.size(); }
};

/// The grid of the `--vary` texts (each parsed as trajopt::parseSweepSpec does) in serpentine
/// order. Throws InputError naming `--vary` for a bad text, a name given twice, no axis, or more
/// than 1000000 points.
StudyPoints gridStudy(const std::vector<std::string>& varies);

/// A box side: "NAME=LO:HI" with LO < HI, both finite. Throws InputError naming `--box`.
struct BoxSide {
  std::string name;
  double low = 0.0, high = 0.0;
};
BoxSide parseBoxSide(const std::string& text);

/// Sampling methods of a box.
enum class SampleMethod { LatinHypercube, Sobol };
/// "lhs" or "sobol"; InputError naming `--method` otherwise.
SampleMethod parseSampleMethod(const std::string& text);

/// N points of the box, reproducible from `seed` on every platform (the generator is
/// std::mt19937_64, whose output the standard fixes, turned into doubles here, not through the
/// implementation-defined std distributions):
///   - LatinHypercube: each side cut into N equal strata, one point in each stratum of each side,
///     the strata paired by independent random permutations (McKay, Beckman and Conover 1979);
///   - Sobol: the first N points of Boost's Sobol sequence (Joe-Kuo direction numbers), shifted
///     by one seeded uniform vector modulo 1 (a Cranley-Patterson rotation, 1976), so that
///     different seeds give different but equally uniform designs.
/// Ordered as a nearest-neighbour chain (chainOrder). Throws InputError naming `--sample` or
/// `--box` (N < 1 or > 100000, no side, a side twice, more than 20 sides for Sobol).
StudyPoints sampleStudy(int count, const std::vector<BoxSide>& box, std::uint64_t seed,
                        SampleMethod method);

/// The points of a CSV file: a header of parameter names, then one row of numbers per point (an
/// optional first line "# format: jumpopt-study-points, version 1"; '#' lines are comments).
/// Read by the repository's CSV reader (files::parseCsvTable); errors name the file, the line and
/// the column. Ordered as a nearest-neighbour chain. Throws InputError.
StudyPoints readStudyPoints(const std::string& path);

/// The points reordered as a greedy nearest-neighbour chain (in distances scaled by each
/// parameter's range): it starts at the point nearest the lower corner and goes on to the
/// nearest point not yet visited (ties: the earlier point). O(N²).
void chainOrder(StudyPoints& points);

/// The distance of two points with each parameter scaled by its range over the study (a
/// parameter with one value counts for nothing), so that a gear ratio of 10..60 and a length of
/// 0.15..0.30 m weigh the same.
class ScaledDistance {
 public:
  explicit ScaledDistance(const StudyPoints& points);
  double operator()(const std::vector<double>& a, const std::vector<double>& b) const;

 private:
  std::vector<double> scale_;
};

}  // namespace jumpopt::study

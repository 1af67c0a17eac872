#pragma once
// A boundary value of the case file that may vary over a patch and in time: a constant
// ([1, 0, 0]), expressions in x, y, z and t (one per component, muparser:
// {expression: ["6*y*(1-y)", "0", "0"]}), or a table along one coordinate, linear between
// its rows ({along: y, table: [[y, v1, ...], ...]} or {along: y, file: FILE.csv}), or
// values per face from a file of rows x, y, z, v1, ... ({faces: FILE.csv}): each face
// takes the row at its centre.
#include <Eigen/Dense>

#include <memory>
#include <string>
#include <vector>

#include "partita/coupling/case_file.hpp"

namespace partita::fluid {

class PatchProfile {
 public:
  // nodes.<fluid>.patches.<name>.<key> with `components` values (3 for a velocity); errors
  // name the file, the key and, for expressions, the position in them.
  static PatchProfile read(const CaseNode& patch, const std::string& key, int components);
  static PatchProfile constant(const std::vector<double>& value);

  bool uniform() const { return kind_ == Kind::Constant; }
  bool varies_in_time() const { return time_dependent_; }
  const std::vector<double>& constant_value() const { return constant_; }
  // The values at the given points (face centres) at time t: values[i * components + c].
  std::vector<double> evaluate(const std::vector<Eigen::Vector3d>& points, double t) const;
  Eigen::Vector3d vector_at(const Eigen::Vector3d& point, double t) const;  // a 3-component profile at one point

 private:
  enum class Kind { Constant, Expression, Table, Faces };
  Kind kind_ = Kind::Constant;
  int components_ = 1;
  std::vector<double> constant_;
  std::vector<std::string> expressions_;
  int along_ = 0;                         // table: the coordinate (0 x, 1 y, 2 z)
  std::vector<double> at_;                // table: its coordinates, increasing
  std::vector<std::vector<double>> rows_;  // table: the values at each; faces: likewise
  std::vector<Eigen::Vector3d> positions_;  // faces: the rows' points
  bool time_dependent_ = false;
  std::string where_;  // "file: key" for errors at evaluation
};

}  // namespace partita::fluid

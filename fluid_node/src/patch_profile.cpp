#include "partita/fluid/patch_profile.hpp"

#include <fmt/format.h>
#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace partita::fluid {
namespace {

// One muparser per expression with x, y, z, t bound to the given doubles.
struct Expressions {
  double x = 0, y = 0, z = 0, t = 0;
  std::vector<std::unique_ptr<mu::Parser>> parsers;
  explicit Expressions(const std::vector<std::string>& texts) {
    for (const auto& text : texts) {
      auto p = std::make_unique<mu::Parser>();
      p->DefineVar("x", &x);
      p->DefineVar("y", &y);
      p->DefineVar("z", &z);
      p->DefineVar("t", &t);
      p->DefineConst("pi", M_PI);
      p->SetExpr(text);
      parsers.push_back(std::move(p));
    }
  }
};

std::vector<std::vector<double>> read_csv_rows(const CaseNode& n, const std::string& key, const std::string& path) {
  std::ifstream in(path);
  if (!in) n.fail(key, fmt::format("cannot read '{}'", path));
  std::vector<std::vector<double>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      while (end && *end == ' ') ++end;
      if (cell.empty() || *end != '\0' || !std::isfinite(v)) numeric = false;
      row.push_back(v);
    }
    if (!numeric) {
      if (rows.empty() && number == 1) continue;  // a header line
      n.fail(key, fmt::format("{} line {}: expected numbers separated by commas", path, number));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

PatchProfile PatchProfile::constant(const std::vector<double>& value) {
  PatchProfile p;
  p.components_ = static_cast<int>(value.size());
  p.constant_ = value;
  return p;
}

PatchProfile PatchProfile::read(const CaseNode& patch, const std::string& key, int components) {
  const YAML::Node node = patch.yaml()[key];
  if (!node || !node.IsMap()) {  // a constant
    const std::vector<double> v = components == 1 ? std::vector<double>{patch.get_double(key)} : patch.get_double_list(key);
    if (static_cast<int>(v.size()) != components) patch.fail(key, fmt::format("needs {} values", components));
    return constant(v);
  }
  const CaseNode n = patch.child(key);
  n.reject_unknown_keys({"expression", "along", "table", "file", "faces"});
  PatchProfile p;
  p.components_ = components;
  p.where_ = fmt::format("{}: {}", patch.file(), patch.key_path(key));
  if (n.has("expression")) {
    if (n.has("table") || n.has("file") || n.has("along")) n.fail("expression", "give an expression or a table, not both");
    p.kind_ = Kind::Expression;
    p.expressions_ = components == 1 && !n.yaml()["expression"].IsSequence() ? std::vector<std::string>{n.get_string("expression")}
                                                                             : n.get_string_list("expression");
    if (static_cast<int>(p.expressions_.size()) != components)
      n.fail("expression", fmt::format("needs {} expressions (one per component), has {}", components, p.expressions_.size()));
    try {
      Expressions e(p.expressions_);
      for (std::size_t i = 0; i < e.parsers.size(); ++i) {
        e.parsers[i]->Eval();  // parses: syntax errors and unknown names now, not at step 1
        const auto& used = e.parsers[i]->GetUsedVar();
        if (used.count("t")) p.time_dependent_ = true;
      }
    } catch (const mu::Parser::exception_type& ex) {
      n.fail("expression", fmt::format("'{}': {} (the variables are x, y, z, t and the constant pi)", ex.GetExpr(), ex.GetMsg()));
    }
    return p;
  }
  if (n.has("faces")) {
    if (n.has("table") || n.has("file") || n.has("along")) n.fail("faces", "give values per face or a table, not both");
    p.kind_ = Kind::Faces;
    const std::string path = n.resolve_path(n.get_string("faces"));
    const auto rows = read_csv_rows(n, "faces", path);
    if (rows.empty()) n.fail("faces", fmt::format("'{}' has no rows", path));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (static_cast<int>(rows[i].size()) != components + 3)
        n.fail("faces", fmt::format("{} row {} has {} numbers: x, y, z and {} value(s) expected", path, i + 1, rows[i].size(), components));
      p.positions_.emplace_back(rows[i][0], rows[i][1], rows[i][2]);
      p.rows_.emplace_back(rows[i].begin() + 3, rows[i].end());
    }
    p.where_ = fmt::format("{}: {} ({})", patch.file(), patch.key_path(key), path);
    return p;
  }
  p.kind_ = Kind::Table;
  const std::string along = n.get_choice("along", {"x", "y", "z"}, "y");
  if (!n.has("along")) n.fail("along", "give the coordinate the table runs along: x, y or z");
  p.along_ = along == "x" ? 0 : along == "y" ? 1 : 2;
  std::vector<std::vector<double>> rows;
  std::string table_key = "table";
  if (n.has("file")) {
    if (n.has("table")) n.fail("file", "give a table or a file, not both");
    table_key = "file";
    rows = read_csv_rows(n, "file", n.resolve_path(n.get_string("file")));
  } else if (n.has("table")) {
    for (const auto& row : n.yaml()["table"]) {
      std::vector<double> r;
      try {
        for (const auto& v : row) r.push_back(v.as<double>());
      } catch (const YAML::Exception&) {
        n.fail("table", "expected rows of numbers [coordinate, value, ...]");
      }
      rows.push_back(std::move(r));
    }
  } else {
    n.fail("table", "give an expression, a table or a file");
  }
  if (rows.size() < 2) n.fail(table_key, "needs at least two rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<int>(rows[i].size()) != components + 1)
      n.fail(table_key, fmt::format("row {} has {} numbers: the coordinate and {} value(s) expected", i + 1, rows[i].size(), components));
    if (i > 0 && !(rows[i][0] > rows[i - 1][0]))
      n.fail(table_key, fmt::format("row {}: the coordinates must increase ({:g} after {:g})", i + 1, rows[i][0], rows[i - 1][0]));
    p.at_.push_back(rows[i][0]);
    p.rows_.emplace_back(rows[i].begin() + 1, rows[i].end());
  }
  return p;
}

std::vector<double> PatchProfile::evaluate(const std::vector<Eigen::Vector3d>& points, double t) const {
  const auto C = static_cast<std::size_t>(components_);
  std::vector<double> out(points.size() * C);
  switch (kind_) {
    case Kind::Constant:
      for (std::size_t i = 0; i < points.size(); ++i) std::copy(constant_.begin(), constant_.end(), out.begin() + static_cast<std::ptrdiff_t>(i * C));
      break;
    case Kind::Expression: {
      Expressions e(expressions_);
      e.t = t;
      for (std::size_t i = 0; i < points.size(); ++i) {
        e.x = points[i].x(), e.y = points[i].y(), e.z = points[i].z();
        for (std::size_t c = 0; c < C; ++c) {
          const double v = e.parsers[c]->Eval();
          if (!std::isfinite(v))
            throw std::runtime_error(fmt::format("{}: expression '{}' is {} at ({:g}, {:g}, {:g}), t = {:g}", where_, expressions_[c], v,
                                                 e.x, e.y, e.z, t));
          out[i * C + c] = v;
        }
      }
      break;
    }
    case Kind::Faces: {
      // The nearest row to each face centre, which must be at it: within 1e-6 of the extent
      // of the rows and faces together (a file for another grid or patch is an error).
      Eigen::AlignedBox3d box;
      for (const auto& x : positions_) box.extend(x);
      for (const auto& x : points) box.extend(x);
      const double tolerance = 1e-6 * std::max(box.diagonal().norm(), 1e-6);
      for (std::size_t i = 0; i < points.size(); ++i) {
        std::size_t best = 0;
        double d2 = INFINITY;
        for (std::size_t r = 0; r < positions_.size(); ++r) {
          const double e = (positions_[r] - points[i]).squaredNorm();
          if (e < d2) d2 = e, best = r;
        }
        if (std::sqrt(d2) > tolerance)
          throw std::runtime_error(fmt::format("{}: no row at face {} (centre ({:.9g}, {:.9g}, {:.9g})); the nearest, row {}, is {:.3g} away",
                                               where_, i + 1, points[i].x(), points[i].y(), points[i].z(), best + 1, std::sqrt(d2)));
        std::copy(rows_[best].begin(), rows_[best].end(), out.begin() + static_cast<std::ptrdiff_t>(i * C));
      }
      break;
    }
    case Kind::Table:
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double s = points[i](along_);
        std::size_t k = static_cast<std::size_t>(std::upper_bound(at_.begin(), at_.end(), s) - at_.begin());
        k = std::clamp<std::size_t>(k, 1, at_.size() - 1);  // the end rows' values beyond the table (clamped)
        const double w = std::clamp((s - at_[k - 1]) / (at_[k] - at_[k - 1]), 0.0, 1.0);
        for (std::size_t c = 0; c < C; ++c) out[i * C + c] = (1 - w) * rows_[k - 1][c] + w * rows_[k][c];
      }
      break;
  }
  return out;
}

Eigen::Vector3d PatchProfile::vector_at(const Eigen::Vector3d& point, double t) const {
  const auto v = evaluate({point}, t);
  return {v.at(0), v.at(1), v.at(2)};
}

}  // namespace partita::fluid

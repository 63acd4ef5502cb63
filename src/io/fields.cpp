// Cells of the output descriptions as JSON, CSV and table text; the plain-text table.

#include "apogee/io/fields.hpp"

#include <cmath>

#include <fmt/format.h>

#include "apogee/io/csv.hpp"
#include "apogee/io/json_writer.hpp"

namespace apogee {

using nlohmann::ordered_json;

ordered_json cell_json(const Cell& c) {
  switch (c.kind) {
    case Cell::Kind::kNumber:
      return c.number;  // to_json_text refuses it unless finite
    case Cell::Kind::kCount:
      return c.count;
    case Cell::Kind::kFlag:
      return c.flag;
    case Cell::Kind::kText:
      return std::string(c.text);
    case Cell::Kind::kList:
      return *c.list;
    case Cell::Kind::kAbsent:
    case Cell::Kind::kNull:
      break;
  }
  return nullptr;
}

void append_cell_csv(std::string& out, const Cell& c) {
  switch (c.kind) {
    case Cell::Kind::kNumber:
      append_number(out, c.number);  // throws PhysicsError unless finite
      return;
    case Cell::Kind::kCount:
      out += std::to_string(c.count);
      return;
    case Cell::Kind::kFlag:
      out += c.flag ? "true" : "false";
      return;
    case Cell::Kind::kText:
      append_csv_field(out, c.text);
      return;
    case Cell::Kind::kList: {
      std::string joined;
      for (const std::string& item : *c.list)
        joined += (joined.empty() ? "" : ";") + item;
      append_csv_field(out, joined);
      return;
    }
    case Cell::Kind::kAbsent:
    case Cell::Kind::kNull:
      return;
  }
}

std::string cell_text(const Cell& c, double scale, int decimals) {
  switch (c.kind) {
    case Cell::Kind::kNumber:
      return std::isfinite(c.number) ? fmt::format("{:.{}f}", c.number * scale, decimals) : "-";
    case Cell::Kind::kCount:
      return std::to_string(c.count);
    case Cell::Kind::kFlag:
      return c.flag ? "yes" : "no";
    case Cell::Kind::kText:
      return c.text.empty() ? "-" : std::string(c.text);
    case Cell::Kind::kList: {
      std::string joined;
      for (const std::string& item : *c.list)
        joined += (joined.empty() ? "" : ", ") + item;
      return joined.empty() ? "-" : joined;
    }
    case Cell::Kind::kAbsent:
    case Cell::Kind::kNull:
      break;
  }
  return "-";
}

void put_at_path(ordered_json& object, std::string_view path, std::string_view unit,
                 ordered_json value, bool merge) {
  ordered_json* at = &object;
  std::string key;
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    std::string_view part = path.substr(start, dot == std::string_view::npos ? dot : dot - start);
    key.assign(part);
    if (const auto u = key.find("{unit}"); u != std::string::npos)
      key.replace(u, 6, unit);
    if (dot == std::string_view::npos)
      break;
    at = &(*at)[key];
    start = dot + 1;
  }
  if (merge && value.is_object()) {  // the block's keys beside the others
    for (const auto& [k, v] : value.items())
      (*at)[k] = std::move(v);
    return;
  }
  (*at)[key] = std::move(value);
}

TextTable::TextTable(std::vector<std::string> headings)
    : headings_(std::move(headings)), numeric_(headings_.size(), false) {}

void TextTable::add(std::vector<std::string> cells) {
  cells.resize(headings_.size());
  rows_.push_back(std::move(cells));
}

void TextTable::set_numeric(std::size_t column, bool numeric) {
  numeric_.at(column) = numeric;
}

std::string TextTable::text() const {
  std::vector<std::size_t> width(headings_.size());
  for (std::size_t c = 0; c < headings_.size(); ++c) {
    width[c] = headings_[c].size();
    for (const auto& row : rows_)
      width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells) {
    std::string out;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::size_t pad = width[c] - cells[c].size();
      if (c > 0)
        out += "  ";
      if (numeric_[c])
        out.append(pad, ' ');
      out += cells[c];
      if (!numeric_[c] && c + 1 < cells.size())
        out.append(pad, ' ');
    }
    while (!out.empty() && out.back() == ' ')
      out.pop_back();
    return out + "\n";
  };
  std::string out = line(headings_);
  for (const auto& row : rows_)
    out += line(row);
  return out;
}

}  // namespace apogee

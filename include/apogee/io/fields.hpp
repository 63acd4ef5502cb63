#pragma once
// An output described once: a list of fields, each with its CSV column, its JSON path, its unit
// and what it means, and one function that reads its value from a row of results. The JSON
// objects, the CSV header and rows, the plain-text table and meta.bookkeeping of an output are
// all produced from its list (optimize_output.hpp, simulate_output.hpp, ...), so they cannot
// drift apart. A field may be JSON-only or CSV-only; its `doc` then says why.

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace apogee {

//! One value of one field, read from a row: absent (the key is left out of the JSON; an empty
//! CSV cell), null (JSON null; empty cell), a number, a count, a flag, a text or a list of texts
//! (a JSON array; in CSV joined by ';'). A number must be finite (writing NaN or infinity
//! throws PhysicsError: no such value is printed as a result); a quantity that may have no
//! value (an impulse's thrust, the Mach number without a speed of sound) is nullable(x). Text
//! and lists are views into the row's results, which outlive the writing.
struct Cell {
  enum class Kind : std::uint8_t { kAbsent, kNull, kNumber, kCount, kFlag, kText, kList };
  Kind kind = Kind::kAbsent;
  double number = 0;
  long long count = 0;
  bool flag = false;
  std::string_view text;
  const std::vector<std::string>* list = nullptr;

  static Cell absent() { return {}; }
  static Cell null() { return with(Kind::kNull); }
  static Cell of(double x) {
    Cell c = with(Kind::kNumber);
    c.number = x;
    return c;
  }
  //! A number, or null for NaN (no value).
  static Cell nullable(double x) { return x == x ? of(x) : null(); }
  static Cell of_count(long long n) {
    Cell c = with(Kind::kCount);
    c.count = n;
    return c;
  }
  static Cell of_flag(bool b) {
    Cell c = with(Kind::kFlag);
    c.flag = b;
    return c;
  }
  static Cell of_text(std::string_view t) {
    Cell c = with(Kind::kText);
    c.text = t;
    return c;
  }
  static Cell of_list(const std::vector<std::string>& l) {
    Cell c = with(Kind::kList);
    c.list = &l;
    return c;
  }
  //! A number when given, else absent.
  template <class Optional>
  static Cell maybe(const Optional& x) {
    return x ? of(*x) : absent();
  }

 private:
  static Cell with(Kind k) {
    Cell c;
    c.kind = k;
    return c;
  }
};

//! Flags of a field.
enum FieldFlag : unsigned {
  kBookkeeping = 1U,  //!< how a result was found, not what it is: `compare` ignores it
  //! A JSON block whose object's keys are written into the enclosing object (a method's own
  //! fields beside the common ones), not under a key of its own.
  kMergeBlock = 2U,
  //! A flight in the launch plane's (docs/theory/plane.md): its CSV column is written only by a
  //! run whose spec has a "launch" or "wind" section, so that every other CSV stays as it was.
  kPlaneOnly = 4U,
};

//! One field of an output over rows of type Row.
template <class Row>
struct Field {
  const char* csv = nullptr;          //!< the CSV column; nullptr: JSON only (`doc` says why)
  const char* json = nullptr;         //!< the JSON path in the row's object ("loads.max_mach");
                                      //!< "{unit}" is the row's decision unit; nullptr: CSV only
  const char* unit = "";              //!< SI unit for people ("m", "m/s", "kg/s", "Pa", "g", "")
  const char* doc = "";               //!< what it is
  Cell (*get)(const Row&) = nullptr;  //!< the value (fields with a column)
  nlohmann::ordered_json (*block)(const Row&) = nullptr;  //!< a JSON-only block; null: absent
  unsigned flags = 0;
};

//! A column of the plain-text table: the field (its CSV name), its heading, the factor from
//! the field's unit to the heading's and the decimals shown.
struct TableColumn {
  const char* field;
  const char* heading;
  double scale = 1.0;
  int decimals = 1;
};

//! The JSON of one cell (absent cells are not written: check first).
nlohmann::ordered_json cell_json(const Cell& c);
//! Appends one CSV cell (RFC 4180 quoting for text), without the separator.
void append_cell_csv(std::string& out, const Cell& c);
//! A cell as the plain-text table shows it: numbers times `scale` with `decimals`, flags
//! yes/no, lists joined by ", ", absent and null "-".
std::string cell_text(const Cell& c, double scale, int decimals);
//! Sets `value` at the dotted `path` of `object` (creating the objects on the way, in order),
//! "{unit}" replaced by `unit`; with `merge`, an object value's keys go into the path's parent
//! (the last component only names the block).
void put_at_path(nlohmann::ordered_json& object, std::string_view path, std::string_view unit,
                 nlohmann::ordered_json value, bool merge);

//! The JSON object of a row: every field with a JSON path whose value is not absent, in order.
template <class Row, std::size_t N>
nlohmann::ordered_json fields_json(std::span<const Field<Row>, N> fields, const Row& row,
                                   std::string_view unit) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const Field<Row>& f : fields) {
    if (!f.json)
      continue;
    if (f.block) {
      nlohmann::ordered_json value = f.block(row);
      if (!value.is_null())
        put_at_path(j, f.json, unit, std::move(value), (f.flags & kMergeBlock) != 0U);
      continue;
    }
    const Cell c = f.get(row);
    if (c.kind != Cell::Kind::kAbsent)
      put_at_path(j, f.json, unit, cell_json(c), false);
  }
  return j;
}

//! The CSV header of the fields with a column, each after a comma; fields with a flag of
//! `without` left out.
template <class Row, std::size_t N>
std::string fields_csv_header(std::span<const Field<Row>, N> fields, unsigned without = 0U) {
  std::string h;
  for (const Field<Row>& f : fields) {
    if (f.csv && (f.flags & without) == 0U) {
      h += ',';
      h += f.csv;
    }
  }
  return h;
}

//! Appends the row's cells of the fields with a column, each after a comma; fields with a flag
//! of `without` left out.
template <class Row, std::size_t N>
void append_fields_csv(std::string& out, std::span<const Field<Row>, N> fields, const Row& row,
                       unsigned without = 0U) {
  for (const Field<Row>& f : fields) {
    if (f.csv && (f.flags & without) == 0U) {
      out += ',';
      append_cell_csv(out, f.get(row));
    }
  }
}

//! The field whose CSV column is `csv`, or nullptr.
template <class Row, std::size_t N>
const Field<Row>* field_named(std::span<const Field<Row>, N> fields, std::string_view csv) {
  for (const Field<Row>& f : fields) {
    if (f.csv && csv == f.csv)
      return &f;
  }
  return nullptr;
}

//! The bookkeeping fields' JSON paths and CSV columns (meta.bookkeeping: `compare` matches
//! them as consecutive components anywhere in a key, key_matches: "search.status" ignores
//! every strategy's, "direct_check" the block wherever it is).
template <class Row, std::size_t N>
void add_bookkeeping(std::vector<std::string>& out, std::span<const Field<Row>, N> fields) {
  for (const Field<Row>& f : fields) {
    if ((f.flags & kBookkeeping) == 0U)
      continue;
    for (const char* name : {f.json, f.csv}) {
      if (name && std::find(out.begin(), out.end(), name) == out.end())
        out.emplace_back(name);
    }
  }
}

//! The description as a Markdown table (docs/reference/outputs.md): CSV column, JSON path, unit
//! and what the field is, one row a field.
template <class Row, std::size_t N>
std::string fields_markdown(std::span<const Field<Row>, N> fields) {
  std::string out = "| CSV column | JSON path | unit | what it is |\n|---|---|---|---|\n";
  auto code = [](const char* name) {
    return name ? "`" + std::string(name) + "`" : std::string("-");
  };
  for (const Field<Row>& f : fields) {
    if (!f.csv && (f.flags & kMergeBlock))
      out += "| - | (its own keys) | " + std::string(f.unit) + " | " + f.doc + " |\n";
    else
      out += "| " + code(f.csv) + " | " + code(f.json) + " | " + f.unit + " | " + f.doc + " |\n";
  }
  return out;
}

//! An aligned plain-text table: a heading line, then one line a row; each column as wide as
//! its widest cell, numbers right-aligned, text left-aligned.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> headings);
  //! A row of cells as shown (cell_text); `numeric` right-aligns a column's cells.
  void add(std::vector<std::string> cells);
  void set_numeric(std::size_t column, bool numeric);
  std::string text() const;

 private:
  std::vector<std::string> headings_;
  std::vector<bool> numeric_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace apogee

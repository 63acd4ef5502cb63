#pragma once
// JSON read strictly: a key repeated in one object is an error (nlohmann keeps the last one
// silently), reported with its JSON pointer and line. The spec reader (spec_json.cpp) and
// compare's reader of outputs (output_records.cpp) both parse through it.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace apogee {

//! A key found twice in one object of a JSON text.
class DuplicateJsonKey : public std::runtime_error {
 public:
  DuplicateJsonKey(std::string pointer, std::string key, std::size_t line);
  //! The JSON pointer of the repeated key (RFC 6901), the key itself included: "/a/0/b".
  const std::string& pointer() const { return pointer_; }
  const std::string& key() const { return key_; }
  //! The line (1-based) of the text where the repeat ends.
  std::size_t line() const { return line_; }

 private:
  std::string pointer_, key_;
  std::size_t line_;
};

//! A JSON-pointer reference token (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string json_pointer_token(const std::string& key);

//! Parses `text` as nlohmann does, refusing a key repeated in one object; `also`, when given,
//! sees every parse event first (a caller's own rules, e.g. a nesting limit) and may throw.
//! @throw DuplicateJsonKey; nlohmann's parse_error and out_of_range as it throws them; what
//! `also` throws.
nlohmann::ordered_json parse_json_unique_keys(
    std::string_view text, const nlohmann::ordered_json::parser_callback_t& also = nullptr);

}  // namespace apogee

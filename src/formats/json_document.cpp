#include "formats/json_document.hpp"

#include "core/error.hpp"

namespace lasyn {

nlohmann::json parse_json_document(std::string_view text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann counts bytes from 1 and prefixes its message with an exception id.
    const std::string detail = e.what();
    const std::size_t id_end = detail.find("] ");
    throw Error::at_byte(file, e.byte > 0 ? e.byte - 1 : 0,
                         "not valid JSON (" +
                             (id_end == std::string::npos ? detail : detail.substr(id_end + 2)) +
                             ")");
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    throw Error(file, std::string("not valid JSON (") + e.what() + ")");
  }
}

}  // namespace lasyn

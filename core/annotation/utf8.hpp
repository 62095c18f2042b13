#pragma once
// UTF-8 validation of annotation texts (notes, names, descriptions): they are exported as JSON, which
// must be UTF-8, so a text that is not is refused where it enters (a typed edit, a file's row).

#include <cstddef>
#include <optional>
#include <string>

namespace haptoscope::annotation {

// The byte offset of the first byte that is not part of well-formed UTF-8 (RFC 3629: no overlongs,
// surrogates or code points above U+10FFFF); nullopt when `text` is valid.
[[nodiscard]] std::optional<std::size_t> invalid_utf8_at(const std::string& text);

}  // namespace haptoscope::annotation

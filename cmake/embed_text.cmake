# Turns a text file into a C++ source defining mrpp::viewer::detail::replay_template().
# Raw string literals have a length limit on some compilers, so the text is split in chunks.
file(READ ${INPUT} content)
string(LENGTH "${content}" total)
set(chunks "")
set(pos 0)
while(pos LESS total)
  string(SUBSTRING "${content}" ${pos} 8000 piece)
  string(APPEND chunks "    R\"mrpp_embed(${piece})mrpp_embed\",\n")
  math(EXPR pos "${pos} + 8000")
endwhile()
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#include <string>\nnamespace mrpp::viewer::detail {\nconst std::string& replay_template() {\n  static const std::string text = [] {\n    std::string s;\n    for (const char* part : {\n${chunks}    \"\"}) s += part;\n    return s;\n  }();\n  return text;\n}\n}  // namespace mrpp::viewer::detail\n")

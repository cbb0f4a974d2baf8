# cmake -DINPUT=file -DOUTPUT=file.cpp -DSYMBOL=name -P EmbedText.cmake
# Writes a .cpp defining `extern const char patchlight::detail::<SYMBOL>[]` with the file's text.
# The text goes through a raw string literal in chunks, well under compilers' literal limits.
file(READ "${INPUT}" _text)
string(LENGTH "${_text}" _len)
set(_out "// Generated from ${INPUT} by cmake/EmbedText.cmake. Do not edit.\n")
string(APPEND _out "namespace patchlight::detail {\nextern const char ${SYMBOL}[];\n")
string(APPEND _out "const char ${SYMBOL}[] =\n")
set(_pos 0)
set(_chunk 4000)
while(_pos LESS _len)
  string(SUBSTRING "${_text}" ${_pos} ${_chunk} _piece)
  string(APPEND _out "R\"pl(${_piece})pl\"\n")
  math(EXPR _pos "${_pos} + ${_chunk}")
endwhile()
string(APPEND _out ";\n}  // namespace patchlight::detail\n")
file(WRITE "${OUTPUT}.tmp" "${_out}")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.tmp")

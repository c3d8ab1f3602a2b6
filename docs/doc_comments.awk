# Doxygen's input filter for sqe's public headers (see Doxyfile.in): prints a header with the
# comments that document something spelled so that Doxygen reads them, and nothing else changed
# (the same lines, so Doxygen's line numbers are the header's):
# - the `//` block after `#pragma once` is the file's description: `///` lines, `@file` at its end;
# - a `//` comment after a declaration or an enumerator on its line documents that member:
#     double beta = 0;  // in [0, 1)   ->   double beta = 0;  ///< in [0, 1)
#   (only when nothing before it on the line is a string or another comment).
function flush_file_comment() {
  if (held != "") print held " @file"
  held = ""
  in_header = 0
}
BEGIN { in_header = 1; held = "" }
in_header && /^\/\/( |$)/ {
  if (held != "") print held
  held = "/" $0
  next
}
in_header && held != "" { flush_file_comment() }
in_header && !/^#pragma once/ { in_header = 0 }
!in_header && match($0, /^[^"\/]*[;,][ \t]*\/\/[^\/!<]/) {
  $0 = substr($0, 1, RLENGTH - 1) "/<" substr($0, RLENGTH)
}
{ print }
END { flush_file_comment() }

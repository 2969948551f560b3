# Writes the man pages of the chop tool, chop(1) and chop-SUBCOMMAND(1), with help2man from
# the tool's own --help: the pages say what --help says, with no second copy to drift.
# The subcommands are those `chop --help` lists.
#   cmake -DCHOP=path/to/chop -DHELP2MAN=... -DGZIP=... -DVERSION=0.1.0 -DOUT=dir -P man_pages.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/work)

function(run_checked)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "${ARGN} failed (${rc}): ${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# The first line of a help text: the command's one-line description.
function(first_line text result)
  string(REGEX REPLACE "\n.*" "" line "${text}")
  set(${result} "${line}" PARENT_SCOPE)
endfunction()

run_checked(${CHOP} --help)
set(help "${run_output}")
string(REGEX MATCH "\nSubcommands:(\n.*)" listing "${help}")
string(REGEX MATCHALL "\n  [a-z][a-z0-9-]*" names "${CMAKE_MATCH_1}")
set(subcommands)
foreach(n IN LISTS names)
  string(STRIP "${n}" n)
  list(APPEND subcommands ${n})
endforeach()
if(NOT subcommands)
  message(FATAL_ERROR "chop --help lists no subcommands:\n${help}")
endif()

# help2man runs a program by its name: each page's program is a script named after the
# page, running the real chop.
function(write_page page description command_words see_also)
  set(script ${OUT}/work/${page})
  file(WRITE ${script} "#!/bin/sh\nexec \"${CHOP}\" ${command_words} \"$@\"\n")
  file(CHMOD ${script} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  file(WRITE ${OUT}/work/${page}.h2m "[SEE ALSO]\n${see_also}\n")
  run_checked(${HELP2MAN} --no-info --no-discard-stderr --section=1 --source=chop "--version-string=${VERSION}"
              "--name=${description}" --include=${OUT}/work/${page}.h2m --output=${OUT}/${page}.1 ${script})
  run_checked(${GZIP} -9nf ${OUT}/${page}.1)
endfunction()

set(page_list)
foreach(sub IN LISTS subcommands)
  list(APPEND page_list "\\fBchop-${sub}\\fR(1)")
endforeach()
list(JOIN page_list ", " all_pages)

first_line("${help}" description)
string(REGEX REPLACE "^chop: " "" description "${description}")
write_page(chop "${description}" "" "${all_pages}; README.md and docs/ in chop's documentation folder (/usr/share/doc/chop from the Debian package).")
foreach(sub IN LISTS subcommands)
  run_checked(${CHOP} ${sub} --help)
  first_line("${run_output}" description)
  write_page(chop-${sub} "${description}" "${sub}" "\\fBchop\\fR(1); README.md and docs/ in chop's documentation folder (/usr/share/doc/chop from the Debian package).")
endforeach()
file(REMOVE_RECURSE ${OUT}/work)

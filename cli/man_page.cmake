# Writes flurry's man page (roff) from the command's own help (each command's and subcommand's
# --help), so that the page cannot drift from the options: run at install time by
# cli/CMakeLists.txt.
#   cmake -DFLURRY=<binary> -DOUT=<flurry.1> -DVERSION=<x.y.z> -P man_page.cmake
cmake_minimum_required(VERSION 3.25)  # the project's policies: if() reads quoted strings as given

# The help of a command line, and the subcommands its "Subcommands:" list names.
function(help_of args out_text out_commands)
  execute_process(COMMAND ${FLURRY} ${args} --help OUTPUT_VARIABLE text RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR "${FLURRY} ${args} --help failed (${failed}): no man page")
  endif()
  set(commands "")
  string(FIND "${text}" "\nSubcommands:\n" at)
  if(at GREATER -1)
    string(SUBSTRING "${text}" ${at} -1 list)
    string(REGEX MATCHALL "\n  [a-z][a-z-]*" names "${list}")
    foreach(name IN LISTS names)
      string(STRIP "${name}" name)
      list(APPEND commands ${name})
    endforeach()
  endif()
  set(${out_text} "${text}" PARENT_SCOPE)
  set(${out_commands} "${commands}" PARENT_SCOPE)
endfunction()

# Every command's help and every subcommand's (bench cloth, farm slurm, ...), in order.
help_of("" help commands)
foreach(command IN LISTS commands)
  if(command STREQUAL "help")
    continue()
  endif()
  help_of("${command}" text subcommands)
  string(APPEND help "\n${text}")
  foreach(sub IN LISTS subcommands)
    help_of("${command};${sub}" text unused)
    string(APPEND help "\n${text}")
  endforeach()
endforeach()
string(REPLACE "${FLURRY}" "flurry" help "${help}")  # the usage lines name the binary's path
string(REPLACE "\\" "\\e" help "${help}")          # roff's escape character, printed
string(REGEX REPLACE "\n([.'])" "\n\\\\&\\1" help "${help}")  # a line's . or ' is no request
get_filename_component(dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
file(WRITE ${OUT} ".TH FLURRY 1 \"\" \"flurry ${VERSION}\" \"User Commands\"
.SH NAME
flurry \\- physically based particle animations, simulated and rendered headless
.SH SYNOPSIS
.B flurry
\\fICOMMAND\\fR [\\fIOPTIONS\\fR]
.br
.B flurry help
\\fICOMMAND\\fR
.SH DESCRIPTION
Every command and its options, as \\fBflurry help\\fR \\fICOMMAND\\fR prints them.
.PP
.nf
${help}
.fi
.SH SEE ALSO
The guides in share/doc/flurry (scene-format.md, commands.md, methods.md) beside this page's
prefix.
")

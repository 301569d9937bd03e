# bash completion for flurry: the commands and each command's options are read from the
# command's own help when completing, so they cannot drift from it. Installed by
# `cmake --install` as share/bash-completion/completions/flurry.
_flurry() {
  local cur=${COMP_WORDS[COMP_CWORD]} words
  if [ "$COMP_CWORD" -eq 1 ]; then
    # The subcommands: the names in `flurry --help`'s "Subcommands:" list.
    words=$(flurry --help 2>/dev/null | sed -n '/^Subcommands:/,$ s/^  \([a-z][a-z-]*\) .*/\1/p')
    mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
  elif [[ $cur == -* ]]; then
    local command=("${COMP_WORDS[1]}")
    # A second word that is no option is a subcommand's (bench accuracy, farm slurm).
    if [ "$COMP_CWORD" -gt 2 ] && [[ ${COMP_WORDS[2]} != -* ]]; then command+=("${COMP_WORDS[2]}"); fi
    words=$(flurry "${command[@]}" --help 2>/dev/null | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u)
    mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
  fi
}
complete -o filenames -F _flurry flurry

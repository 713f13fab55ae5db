# bash completion for ecgtwin: the verbs, then the options of the verb being typed. Both
# are read from the binary's own --help, so they always match the installed version.
# Installed to /usr/share/bash-completion/completions/ecgtwin; to try it from the
# sources: source completion/ecgtwin.bash

_ecgtwin_verbs() {
  "$1" --help 2>/dev/null | awk '/^Subcommands:/ { s = 1; next }
    s && /^  [a-z]/ { print $1; next } s && !/^ / { s = 0 }'
}

# Option names are the first column of the option lines (-o,--output TEXT ...).
_ecgtwin_options() {
  "$1" "$2" --help 2>/dev/null | awk '/^ +-/ { n = split($1, names, ",");
    for (i = 1; i <= n; i++) print names[i] }'
}

_ecgtwin() {
  local cur=${COMP_WORDS[COMP_CWORD]} exe=${COMP_WORDS[0]} verb="" i
  for ((i = 1; i < COMP_CWORD; i++)); do
    case ${COMP_WORDS[i]} in
      -*) ;;
      *) verb=${COMP_WORDS[i]}; break ;;
    esac
  done
  COMPREPLY=()
  if [[ -z $verb ]]; then
    if [[ $cur == -* ]]; then
      COMPREPLY=($(compgen -W "--help --version" -- "$cur"))
    else
      COMPREPLY=($(compgen -W "$(_ecgtwin_verbs "$exe")" -- "$cur"))
    fi
  elif [[ $cur == -* ]]; then
    COMPREPLY=($(compgen -W "$(_ecgtwin_options "$exe" "$verb")" -- "$cur"))
  else
    compopt -o filenames 2>/dev/null
    COMPREPLY=($(compgen -f -- "$cur"))
  fi
}
complete -F _ecgtwin ecgtwin

# Bash completion for the wbcd tools (docs/tools.md, "Bash completion"). Installed once per tool
# name into bash-completion's folder (tools/completion/completion.cmake); the words come from the
# tool's own --help, whose format every tool shares (common/command_line.h):
#   "commands:" entries    "  NAME  description"          (wbcd-model, wbcd-qp, wbcd-sim)
#   options                "  --name [METAVAR]  description"
#   arguments              "  METAVAR  description"; "a | b | c" descriptions are the choices
# so a new option completes without touching this file.

# The entries "  WORD ..." of section $2 ("commands:", "options:", "arguments:") of help $1.
_wbcd_section() {
  sed -n "/^$2\$/,/^\$/p" <<<"$1" | sed -n 's/^  \([^ ]\{1,\}\)\( [^ ]\{1,\}\)\{0,1\}\( .*\)\{0,1\}$/\1\2/p'
}

_wbcd_complete() {
  local tool=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]} prev=""
  [ "$COMP_CWORD" -gt 0 ] && prev=${COMP_WORDS[COMP_CWORD - 1]}
  COMPREPLY=()
  local help
  help=$("$tool" --help 2>/dev/null) || return 0
  local commands
  commands=$(_wbcd_section "$help" "commands:" | cut -d' ' -f1)
  if [ -n "$commands" ]; then
    if [ "$COMP_CWORD" -eq 1 ]; then
      mapfile -t COMPREPLY < <(compgen -W "$commands --help --version" -- "$cur")
      return 0
    fi
    help=$("$tool" "${COMP_WORDS[1]}" --help 2>/dev/null) || return 0
  fi
  local line name metavar
  # The value of an option: files for what names a file or a folder, nothing otherwise.
  if [[ "$prev" == --* ]]; then
    while read -r name metavar; do
      [ "$name" = "$prev" ] || continue
      case "$metavar" in
        "") break ;;  # a flag: fall through to the next word
        DIR) mapfile -t COMPREPLY < <(compgen -d -- "$cur"); return 0 ;;
        FILE | YAML | SCRIPT | LOG | *.yaml | *.json | *.qp | *.urdf)
          mapfile -t COMPREPLY < <(compgen -f -- "$cur"); compopt -o filenames 2>/dev/null
          return 0 ;;
        *) return 0 ;;
      esac
    done < <(_wbcd_section "$help" "options:")
  fi
  if [[ "$cur" == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$(_wbcd_section "$help" "options:" | cut -d' ' -f1)" -- "$cur")
    return 0
  fi
  # An argument: its choices when the help lists them ("a | b | c"), else files.
  local choices
  choices=$(sed -n '/^arguments:$/,/^$/p' <<<"$help" |
    sed -n 's/^  [^ ]\{1,\} \{2,\}\([a-z-]\{1,\}\( | [a-z-]\{1,\}\)\{1,\}\).*/\1/p' | tr -d '|')
  if [ -n "$choices" ]; then
    mapfile -t COMPREPLY < <(compgen -W "$choices" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -f -- "$cur"); compopt -o filenames 2>/dev/null
  fi
  return 0
}

complete -F _wbcd_complete wbcd wbcd-planner wbcd-cmd wbcd-rig wbcd-sim wbcd-log wbcd-model \
  wbcd-qp wbcd-status

# What the tools share, sourced by them (`. tools/flags.sh` once in the repository's root).
#
#   take_flags NAME... -- "$@"
# reads the leading `--NAME VALUE` pairs of the words after `--` into the shell variables
# of those names, and stops at the first word that is not one of the flags; the words
# from there on are left in the array `rest` (each tool says what it makes of them).
take_flags() {
    local names=() name
    while [[ $1 != -- ]]; do
        names+=("$1")
        shift
    done
    shift
    while [[ $# -gt 0 ]]; do
        for name in "${names[@]}" ""; do
            [[ $1 != "--$name" ]] || break
        done
        [[ -n $name ]] || break
        printf -v "$name" '%s' "$2"
        shift 2
    done
    rest=("$@")
}

//! `formation completions SHELL`: the shell's completion script for every command and
//! option, on standard output (for example
//! `formation completions bash > ~/.local/share/bash-completion/completions/formation`).

use clap::CommandFactory;
use clap_complete::Shell;

use super::Cli;

/// Writes the completion script of `shell` to standard output.
pub(super) fn completions(shell: Shell) {
    let mut command = Cli::command();
    clap_complete::generate(shell, &mut command, "formation", &mut std::io::stdout());
}

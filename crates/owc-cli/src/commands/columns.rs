use std::io::Write;

use crate::CliError;

/// Prints the column table of `frequency_domain.csv` as Markdown.
pub fn run(stdout: &mut dyn Write) -> Result<(), CliError> {
    writeln!(stdout, "| column | unit | meaning |")?;
    writeln!(stdout, "|---|---|---|")?;
    for column in owc_core::frequency_domain_columns() {
        writeln!(
            stdout,
            "| `{}` | {} | {} |",
            column.name, column.unit, column.description
        )?;
    }
    Ok(())
}

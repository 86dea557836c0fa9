//! What a fuzz target made of one input, and the rule every refusal must meet (shared by the
//! targets and the input-file targets).

/// What a target made of one input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// The input was accepted; the text sums up what it held (a class for the feedback: inputs
    /// of a new shape are kept and mutated further).
    Accepted(String),
    /// The input was refused with this message (an input error).
    Rejected(String),
}

/// A refusal: an input error whose message starts with one of `files` (the input, or a file it
/// names, such as a case's table).
pub fn rejected(error: owc_core::Error, files: &[&str]) -> Outcome {
    let message = error.to_string();
    assert!(
        error.is_input_error(),
        "a checker may only refuse input, got a solver error: {message}"
    );
    assert!(
        files.iter().any(|file| message.starts_with(file)),
        "the message does not name the file ({}): {message}",
        files.join(" or ")
    );
    Outcome::Rejected(message)
}

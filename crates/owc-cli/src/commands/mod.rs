/// `owc check`.
pub mod check;
/// `owc columns`.
pub mod columns;
/// `owc run`.
pub mod run;

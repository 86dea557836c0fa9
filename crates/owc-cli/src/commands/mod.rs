/// `owc check`.
pub mod check;
/// `owc columns`.
pub mod columns;
/// `owc hydro`.
pub mod hydro;
/// `owc run`.
pub mod run;

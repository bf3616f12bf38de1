//! Lint rules over a document and its model.

pub mod codes;

//! The windowed context (placeholder).

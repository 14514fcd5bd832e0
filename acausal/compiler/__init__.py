"""The compiler: one module per stage, each with a printable intermediate form."""

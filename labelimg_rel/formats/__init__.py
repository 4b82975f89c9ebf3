"""File formats: pure functions between files and the model. No Qt here."""

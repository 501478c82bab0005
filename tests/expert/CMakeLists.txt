# Tests for expert/ land here.

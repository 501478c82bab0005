# Tests for policies/ land here.

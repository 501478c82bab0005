# Tests for dagger/ land here.

# The DAgger collector (issue 6) lands here.

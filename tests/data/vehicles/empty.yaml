# Bad input: nothing but comments.  Expect ESCHEMA.

# framework tests

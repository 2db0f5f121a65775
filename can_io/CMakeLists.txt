# can_io: see the issues that build this module.

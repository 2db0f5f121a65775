# dds: see the issues that build this module.

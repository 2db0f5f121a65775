# CAN protocol and transport tests

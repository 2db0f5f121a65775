# vcan runner

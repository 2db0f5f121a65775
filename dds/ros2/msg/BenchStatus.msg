# The bench's status: every 0.5 s of simulated time and once at the end of
# the run (DDS topic rt/hugbench/status with hugbench --ros2-names; ROS 2
# topic /hugbench/status; reliable, transient local).  The same fields, in
# the same order, as struct BenchStatus of dds/idl/hugbench.idl.in
# (tests/dds/test_ros2_msgs.py checks it).  Units: SI.

string run_id             # the run's id
string scenario_id        # the scenario's id
string scenario_title     # the scenario's title
string clock              # "lockstep" or "realtime"
string can_interface      # CAN interface, or "in-process"
uint8 run_state           # 1 running, 3 ended, 4 aborted
float64 t                 # simulated time, s
float64 duration          # s
float64 step              # s
uint64 cycles             # control cycles
uint64 cycles_late        # lockstep: cycles answered without the full command set
float64 latency_p50       # wake latency, s (real time only)
float64 latency_p99       # wake latency, s (real time only)
float64 latency_max       # wake latency, s (real time only)
uint64 overruns           # steps that ran past their period (real time only)
uint64 can_tx             # CAN frames sent
uint64 can_rx             # CAN frames received
uint64 can_rx_rejected    # CAN frames received and rejected
uint64 can_tx_errors      # CAN frames that could not be sent
uint32 faults_active      # bit k: a fault of kind k is active
string faults             # the active faults' names, comma-separated
uint32 checks             # the scenario's checks
uint32 checks_passed      # checks decided: passed
uint32 checks_failed      # checks decided: failed or not evaluated
uint32 checks_pending     # checks not decided yet
uint64 dds_dropped        # samples the publisher could not take in time
uint8 can_controller      # 0 none (in-process bus) or not read, 1 virtual (vcan: what follows does not apply), 2 a CAN controller, 3 another kind
uint8 can_state           # 0 error-active, 1 error-warning, 2 error-passive, 3 bus-off, 4 stopped, 5 sleeping; 255 unknown or does not apply
uint32 can_bitrate        # bit/s (0: unknown or does not apply)
uint16 can_tx_error_counter # the CAN controller's transmit error counter (TEC)
uint16 can_rx_error_counter # the CAN controller's receive error counter (REC)
uint32 can_bus_errors     # bus errors the driver counted
uint32 can_error_passive  # changes to error-passive the driver counted
uint32 can_bus_off        # bus-offs the driver counted
uint32 can_restarts       # restarts after bus-off the driver counted
float64 start_time        # wall-clock time the run started, s since 1970-01-01 UTC (the time in run_id)

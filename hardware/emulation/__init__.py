"""Device emulators: Protocol 2.0 devices (XM430, OpenCR) on a pty and CiA 402 drives on a virtual CAN bus.

Callers import each emulator from its module (`hardware.emulation.cia402_drive` brings canopen
and python-can, which only the CANopen emulation needs).
"""

__all__: list[str] = []

"""Bus drivers on dynamixel_sdk (Protocol 2.0: direct XM430 bus, OpenCR) and canopen (CiA 402 wheel drives)."""

__all__: list[str] = []

"""Dynamixel Protocol 2.0 on the wire: CRC, byte stuffing, packets and a stream parser (used by the emulators)."""

from hardware.protocol.byte_stuffing import stuff, unstuff
from hardware.protocol.crc16 import crc16
from hardware.protocol.packet import Packet
from hardware.protocol.packet_parser import PacketParser

__all__ = [
    "Packet",
    "PacketParser",
    "crc16",
    "stuff",
    "unstuff",
]

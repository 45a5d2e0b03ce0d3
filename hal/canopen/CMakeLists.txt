# hal_canopen: the CANopen master (CiA 301): NMT, SYNC, SDO client, PDO mapping and process
# image, heartbeat producer and consumer, EMCY. Frames only: no device semantics.

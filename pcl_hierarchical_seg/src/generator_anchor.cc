// Keeps hps_generator a valid library while src/generator/ is empty.

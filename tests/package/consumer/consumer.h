#pragma once

bool UnstrainedLengthOfLevelCable(float horizontal_force_n, float* length_m);
bool EncodeSync(unsigned counter, unsigned char* first_byte, unsigned* id);
